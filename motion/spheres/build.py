"""Sphere approximations of a robot's links, generated from its collision geometry (the sphere model's data).

Conservative by construction: each link's collision geometry (as PyBullet loads it: a
mesh becomes the convex hull of its vertices; a cylinder is covered by a circumscribed
prism) is turned into surface triangles, the triangles are cut until no edge is longer
than ``MAX_EDGE_M``, and every triangle is given wholly to one sphere, whose radius then
reaches its triangles' farthest vertex plus ``MARGIN_M``. A sphere is convex, so it holds
each triangle whose three corners it holds: the union of the spheres holds the whole
surface. Centres are chosen among points sampled inside the hull by a greedy set cover
in which a centre at depth ``d`` may reach ``d + bulge`` (so spheres sit in the link's
volume and bulge out of it little); the smallest bulge of ``BULGES_M`` that needs at most
``MAX_SPHERES`` spheres per shape is kept. Each shape of a link is covered on its own.

Stored as JSON under ``motion/spheres/data/spheres/<urdf name>.json`` (link name ->
``[[x, y, z, r], ...]`` in the URDF link frame, with a signature of the link's collision
shapes so stale data is noticed and rebuilt). ``spheres_for(client, body)`` loads the data
of a loaded robot and builds (and writes) it when missing or stale.

    python -m motion.spheres.build ROBOT.urdf [ROBOT.urdf ...]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pybullet as p
from scipy.spatial import ConvexHull

from core.errors import BackendError

DATA_DIR = Path(__file__).resolve().parent / "data"
MARGIN_M = 0.002  # beyond the farthest covered vertex: PyBullet's own shape margins are below it
MAX_EDGE_M = 0.015  # surface triangles are cut until every edge is this short (or see below)
BULGES_M = (0.004, 0.006, 0.008, 0.011, 0.015, 0.02, 0.03)  # how far a sphere may reach out of the hull
MAX_SPHERES = 16  # per collision shape
EDGES_PER_EXTENT = 12  # large shapes: edges up to 1/12 of the shape's largest extent
CANDIDATES = 800  # sphere centres to choose from, sampled inside the hull
CYLINDER_SIDES = 24
INTERIOR_SAMPLES = 4000


# --------------------------------------------------------------- shape geometry
def _quat_matrix(q) -> np.ndarray:
    return np.asarray(p.getMatrixFromQuaternion(q), float).reshape(3, 3)


def mesh_vertices(filename: str, scale) -> np.ndarray:
    """The ``v`` lines of an OBJ file, scaled (PyBullet hulls exactly these points)."""
    path = Path(filename)
    if not path.is_file():
        raise BackendError(f"collision mesh {filename!r}: file not found (expected an OBJ file)")
    rows = [line.split()[1:4] for line in path.read_text().splitlines() if line.startswith("v ")]
    if len(rows) < 4:
        raise BackendError(f"collision mesh {filename!r}: expected at least 4 vertices, got {len(rows)}")
    return np.asarray(rows, float) * np.asarray(scale, float)


def shape_points(shape) -> np.ndarray:
    """Points whose convex hull holds one ``getCollisionShapeData`` entry, in the shape's frame."""
    kind, dims, filename = shape[2], shape[3], shape[4]
    if kind == p.GEOM_MESH:
        return mesh_vertices(filename.decode() if isinstance(filename, bytes) else filename, dims)
    if kind == p.GEOM_BOX:
        half = np.asarray(dims, float) / 2
        return np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half
    if kind in (p.GEOM_CYLINDER, p.GEOM_CAPSULE):
        height, radius = float(dims[0]), float(dims[1])
        half = height / 2 + (radius if kind == p.GEOM_CAPSULE else 0.0)
        ring_r = radius / np.cos(np.pi / CYLINDER_SIDES)  # circumscribed polygon
        angles = np.arange(CYLINDER_SIDES) * 2 * np.pi / CYLINDER_SIDES
        ring = np.column_stack([ring_r * np.cos(angles), ring_r * np.sin(angles)])
        return np.vstack([np.column_stack([ring, np.full(len(ring), z)]) for z in (-half, half)])
    if kind == p.GEOM_SPHERE:
        r = float(dims[0])
        return np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * r
    raise BackendError(f"collision shape type {kind}: expected a mesh, box, cylinder, capsule or sphere")


def frame_from_shape(shape, frame_from_inertial: tuple) -> tuple[np.ndarray, np.ndarray]:
    """(rotation, translation) of a shape in the link frame (PyBullet gives it in the inertial frame)."""
    position, orientation = p.multiplyTransforms(frame_from_inertial[0], frame_from_inertial[1], shape[5], shape[6])
    return _quat_matrix(orientation), np.asarray(position, float)


def link_shapes(client: int, body: int, link: int) -> list[np.ndarray]:
    """Hull points of each collision shape of ``link``, in its URDF link frame."""
    if link == -1:
        frame_from_inertial = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))  # a base's frame is its inertial frame
    else:
        info = p.getDynamicsInfo(body, link, physicsClientId=client)
        frame_from_inertial = (info[3], info[4])
    points = []
    for shape in p.getCollisionShapeData(body, link, physicsClientId=client):
        rotation, translation = frame_from_shape(shape, frame_from_inertial)
        points.append(shape_points(shape) @ rotation.T + translation)
    return points


def shape_signature(client: int, body: int, link: int) -> list:
    """What the spheres of a link were built from (type, dimensions, mesh file, local frame)."""
    rows = []
    for shape in p.getCollisionShapeData(body, link, physicsClientId=client):
        name = Path(shape[4].decode() if isinstance(shape[4], bytes) else str(shape[4])).name
        rows.append([int(shape[2]), [round(float(v), 5) for v in shape[3]], name,
                     [round(float(v), 5) for v in (*shape[5], *shape[6])]])
    return rows


# --------------------------------------------------------------- covering
def _surface_triangles(points: np.ndarray, max_edge: float) -> tuple[ConvexHull, np.ndarray]:
    """The hull of ``points`` and its surface as triangles (T, 3, 3), cut until edges <= ``max_edge``."""
    hull = ConvexHull(points)
    triangles = points[hull.simplices]
    while True:
        edges = np.linalg.norm(triangles - np.roll(triangles, 1, axis=1), axis=2).max(axis=1)
        long = edges > max_edge
        if not long.any():
            return hull, triangles
        a, b, c = (triangles[long, i] for i in range(3))
        ab, bc, ca = (a + b) / 2, (b + c) / 2, (c + a) / 2
        pieces = np.concatenate([np.stack(t, axis=1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
        triangles = np.concatenate([triangles[~long], pieces])


def _inside_depth(hull: ConvexHull, points: np.ndarray) -> np.ndarray:
    """Distance from each point to the hull's boundary (> 0 inside)."""
    return -(points @ hull.equations[:, :3].T + hull.equations[:, 3]).max(axis=1)


def cover(points: np.ndarray, *, seed: int = 0, margin: float = MARGIN_M, max_edge: float = MAX_EDGE_M,
          max_spheres: int = MAX_SPHERES) -> np.ndarray:
    """Spheres (k, 4: x, y, z, r) whose union holds the surface of the convex hull of ``points``.

    Greedy set cover: a candidate centre inside the hull at depth ``d`` may grow to
    ``d + bulge``; the candidate that holds the most uncovered triangles is taken, until
    every triangle is held. The smallest ``bulge`` of ``BULGES_M`` that needs at most
    ``max_spheres`` spheres wins (the last one otherwise).
    """
    lo, hi = points.min(axis=0), points.max(axis=0)
    hull, triangles = _surface_triangles(points, max(max_edge, float(np.max(hi - lo)) / EDGES_PER_EXTENT))
    rng = np.random.default_rng(seed)
    samples = rng.uniform(lo, hi, (INTERIOR_SAMPLES, 3))
    samples = samples[_inside_depth(hull, samples) > 0][:CANDIDATES]
    candidates = np.vstack([samples, points.mean(axis=0, keepdims=True)])
    depth = np.maximum(_inside_depth(hull, candidates), 0.0)
    need = np.vstack([np.linalg.norm(triangles[None] - chunk[:, None, None, :], axis=3).max(axis=2)
                      for chunk in np.array_split(candidates, max(1, len(candidates) // 100))]) + margin
    best = None
    for bulge in BULGES_M:
        spheres = _greedy(candidates, need, depth + bulge)
        if best is None or len(spheres) < len(best):
            best = spheres
        if len(spheres) <= max_spheres:
            return spheres
    return best


def _greedy(candidates: np.ndarray, need: np.ndarray, reach: np.ndarray) -> np.ndarray:
    """Spheres at ``candidates`` (radius <= ``reach``) holding every triangle; each sphere's
    radius shrinks to the triangles it was given. ``need``: (candidates, triangles) radii."""
    holds = need <= reach[:, None]
    left = np.ones(need.shape[1], bool)
    spheres = []
    while left.any():
        gain = (holds & left).sum(axis=1)
        j = int(gain.argmax())
        if gain[j] == 0:  # no candidate reaches these triangles: take the one needing the least
            t = int(np.flatnonzero(left)[0])
            j = int(need[:, t].argmin())
            mine = left & (need[j] <= need[j, t])
        else:
            mine = left & holds[j]
        spheres.append([*candidates[j], float(need[j, mine].max())])
        left &= ~mine
    return np.asarray(spheres)


# --------------------------------------------------------------- data files
def robot_name(client: int, body: int) -> str:
    return p.getBodyInfo(body, physicsClientId=client)[1].decode()


def link_name(client: int, body: int, link: int) -> str:
    if link == -1:
        return p.getBodyInfo(body, physicsClientId=client)[0].decode()
    return p.getJointInfo(body, link, physicsClientId=client)[12].decode()


def build(client: int, body: int) -> dict:
    """The sphere data of a loaded robot: ``{"robot": name, "links": {link: {"shapes", "spheres"}}}``."""
    links = {}
    for link in range(-1, p.getNumJoints(body, physicsClientId=client)):
        shapes = link_shapes(client, body, link)
        if not shapes:
            continue
        spheres = np.vstack([cover(points) for points in shapes])
        links[link_name(client, body, link)] = {
            "shapes": shape_signature(client, body, link),
            "spheres": [[round(float(v), 6) for v in s[:3]] + [round(float(s[3]) + 5e-6, 6)] for s in spheres],
        }
    return {"robot": robot_name(client, body), "margin_m": MARGIN_M, "links": links}


def data_path(name: str, directory: Path = DATA_DIR) -> Path:
    if not name or any(c in name for c in "/\\") or name.startswith("."):
        raise BackendError(f"robot name {name!r}: expected a plain URDF robot name for a data file")
    return directory / f"{name}.json"


def _fresh(data: dict, client: int, body: int) -> bool:
    links = data.get("links", {})
    for link in range(-1, p.getNumJoints(body, physicsClientId=client)):
        shapes = shape_signature(client, body, link)
        entry = links.get(link_name(client, body, link))
        if shapes and (entry is None or json.loads(json.dumps(shapes)) != entry["shapes"]):
            return False
    return True


_BUILT: dict = {}  # data built in this process, by data file (when the file could not be written)


def spheres_for(client: int, body: int, *, directory: Path = DATA_DIR) -> dict:
    """The stored sphere data of ``body``'s URDF; built and written when missing or stale
    (kept for the process when the data directory is read-only, as in an installed package)."""
    path = data_path(robot_name(client, body), directory)
    for data in ([json.loads(path.read_text())] if path.is_file() else []) + ([_BUILT[path]] if path in _BUILT else []):
        if _fresh(data, client, body):
            return data
    data = _BUILT[path] = build(client, body)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data, indent=1) + "\n")
    except OSError:
        pass  # a read-only install: the data lives in this process only
    return data


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Build the sphere data of robots from their URDFs.")
    parser.add_argument("urdf", nargs="+", help="URDF files (each loaded in a DIRECT PyBullet client)")
    args = parser.parse_args(argv)
    client = p.connect(p.DIRECT)
    try:
        for urdf in args.urdf:
            if not Path(urdf).is_file():
                raise SystemExit(f"{urdf}: no such URDF file")
            body = p.loadURDF(urdf, useFixedBase=True, physicsClientId=client)
            data = build(client, body)
            path = data_path(data["robot"])
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps(data, indent=1) + "\n")
            count = sum(len(entry["spheres"]) for entry in data["links"].values())
            print(f"{path}: {len(data['links'])} links, {count} spheres")
    finally:
        p.disconnect(client)
    return 0


if __name__ == "__main__":
    sys.exit(main())
