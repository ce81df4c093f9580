"""The arrays the compiled sphere test reads (``motion.spheres.kernel``), built once.

Per moving group (a link that a planned joint moves, or the held object), in the frame
of the planned joint it is rigid to: its spheres (padded to a common count), their
bounding sphere, and its convex hull (vertices and de-duplicated face planes) for the
second, exact-geometry level of the test. Distance tables are flattened into one array.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p
from scipy.spatial import ConvexHull

from motion.params import DEFAULT
from motion.spheres.primitives import shape_primitive
from motion.spheres.build import link_name, link_shapes, robot_name, shape_signature

#: the default of ``MotionParams.held_cells_per_extent``: the held object's box is cut into
#: cells of at most 1/3 of its largest extent
HELD_CELLS = DEFAULT.held_cells_per_extent
_BOX_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)


def transform(matrix: np.ndarray, points: np.ndarray) -> np.ndarray:
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def box_cells(half: np.ndarray, cells: int = HELD_CELLS) -> np.ndarray:
    """Spheres (k, 4) circumscribing the cells of a box of half extents ``half`` (its centre at 0)."""
    size = float(np.max(2 * half)) / cells
    counts = np.maximum(1, np.ceil(2 * half / size).astype(int))
    step = 2 * half / counts
    axes = [-half[i] + step[i] * (np.arange(counts[i]) + 0.5) for i in range(3)]
    centres = np.array(np.meshgrid(*axes, indexing="ij")).reshape(3, -1).T
    return np.column_stack([centres, np.full(len(centres), float(np.linalg.norm(step / 2)))])


def hull_of(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (V, 3) and face planes (H, 4: unit normal n, offset d; n.x + d <= 0 inside)
    of the convex hull of ``points``; coplanar facets give one plane."""
    hull = ConvexHull(points)
    planes = np.unique(np.round(hull.equations, 9), axis=0)
    return points[hull.vertices], planes


@dataclass
class Group:
    """One moving group in the frame ``frame``: ``spheres`` (k, 4), hull ``vertices`` (V, 3) and
    ``planes`` (H, 4)."""

    frame: int
    spheres: np.ndarray
    vertices: np.ndarray
    planes: np.ndarray


_LINK_HULLS: dict = {}  # (robot, link name, shape signature) -> hull in the link frame (reading meshes is slow)


def link_hull(client: int, body: int, link: int) -> tuple[np.ndarray, np.ndarray]:
    """The hull (vertices, planes) of all of a link's collision shapes, in its URDF link frame."""
    key = (robot_name(client, body), link_name(client, body, link), repr(shape_signature(client, body, link)))
    if key not in _LINK_HULLS:
        _LINK_HULLS[key] = hull_of(np.vstack(link_shapes(client, body, link)))
    return _LINK_HULLS[key]


def _moved_planes(matrix: np.ndarray, planes: np.ndarray) -> np.ndarray:
    normals = planes[:, :3] @ matrix[:3, :3].T
    return np.column_stack([normals, planes[:, 3] - normals @ matrix[:3, 3]])


def link_group(client: int, body: int, chain, link: int, spheres: np.ndarray) -> Group:
    """A link's stored spheres and its hull (link frame), moved into its chain frame."""
    frame_from_link = chain.frame_from_link[link]
    vertices, planes = link_hull(client, body, link)
    moved = np.column_stack([transform(frame_from_link, spheres[:, :3]), spheres[:, 3]])
    return Group(chain.frame_of[link], moved, transform(frame_from_link, vertices),
                 _moved_planes(frame_from_link, planes))


def held_group(client: int, chain, held, *, cells: int = HELD_CELLS) -> Group:
    """The held object's shapes as boxes: cell spheres (``box_cells``) and box corners, in the holding link's frame."""
    frame_from_object = chain.frame_from_link[held.link] @ held.link_from_object.matrix()
    spheres, corners = [], []
    object_pose = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))  # shapes in the object's (base inertial) frame
    for shape in p.getCollisionShapeData(held.body, -1, physicsClientId=client):
        rotation, centre, half, _ = shape_primitive(shape, object_pose)
        balls = box_cells(half, cells)
        spheres.append(np.column_stack([transform(frame_from_object, balls[:, :3] @ rotation.T + centre),
                                        balls[:, 3]]))
        corners.append(transform(frame_from_object, (_BOX_CORNERS * half) @ rotation.T + centre))
    return Group(chain.frame_of[held.link], np.vstack(spheres), *hull_of(np.vstack(corners)))


class GroupArrays:
    """The groups padded into arrays: ``local`` (G, K, 3), ``radius`` (G, K), ``sphere_count``,
    ``bound_centre`` (G, 3), ``bound_radius``, ``hull_vertices`` (G, V, 3), ``hull_count``,
    ``hull_planes`` (G, H, 4), ``plane_count``, ``group_frame``."""

    def __init__(self, groups: list[Group]):
        hulls = [(g.vertices, g.planes) for g in groups]
        count = len(groups)
        width = max(len(g.spheres) for g in groups)
        self.group_frame = np.array([g.frame for g in groups], np.int64)
        self.local = np.zeros((count, width, 3))
        self.radius = np.zeros((count, width))
        self.sphere_count = np.array([len(g.spheres) for g in groups], np.int64)
        self.bound_centre = np.zeros((count, 3))
        self.bound_radius = np.zeros(count)
        self.hull_vertices = np.zeros((count, max(len(v) for v, _ in hulls), 3))
        self.hull_count = np.array([len(v) for v, _ in hulls], np.int64)
        self.hull_planes = np.zeros((count, max(len(h) for _, h in hulls), 4))
        self.plane_count = np.array([len(h) for _, h in hulls], np.int64)
        for g, (group, (vertices, planes)) in enumerate(zip(groups, hulls)):
            spheres = group.spheres
            self.local[g, : len(spheres)] = spheres[:, :3]
            self.radius[g, : len(spheres)] = spheres[:, 3]
            centre = (spheres[:, :3].min(axis=0) + spheres[:, :3].max(axis=0)) / 2
            self.bound_centre[g] = centre
            self.bound_radius[g] = float(np.max(np.linalg.norm(spheres[:, :3] - centre, axis=1) + spheres[:, 3]))
            self.hull_vertices[g, : len(vertices)] = vertices
            self.hull_planes[g, : len(planes)] = planes

    def arrays(self) -> dict:
        names = ("group_frame", "local", "radius", "sphere_count", "bound_centre", "bound_radius", "hull_vertices",
                 "hull_count", "hull_planes", "plane_count")
        return {name: getattr(self, name) for name in names}


def table_arrays(tables: list[tuple[int, int, object]]) -> dict:
    """Distance tables ``(group_a, group_b, PairTable)`` flattened for the kernel: columns
    (T, 2) (-1: unused), lower (T, 2), step (T, 2), rate (T, 2: metres per grid step), shape
    (T, 2), offset (T,), values (flat: PyBullet's distances at the grid points), groups (T, 2)."""
    count = len(tables)
    columns = np.full((count, 2), -1, np.int64)
    lower, step, rate = np.zeros((count, 2)), np.ones((count, 2)), np.zeros((count, 2))
    shape, offset = np.ones((count, 2), np.int64), np.zeros(count, np.int64)
    values, start = [], 0
    for t, (_, _, table) in enumerate(tables):
        n = len(table.columns)
        columns[t, :n], lower[t, :n], step[t, :n] = table.columns, table.lower, table.step
        rate[t, :n] = table.rates * table.step
        shape[t, :n] = table.values.shape
        offset[t] = start
        values.append(np.ascontiguousarray(table.values, float).ravel())
        start += table.values.size
    return {"table_columns": columns, "table_lower": lower, "table_step": step, "table_rate": rate,
            "table_shape": shape, "table_offset": offset,
            "table_values": np.concatenate(values) if values else np.zeros(1),
            "table_groups": np.array([(a, b) for a, b, _ in tables], np.int64).reshape(count, 2)}


def pack(arrays: dict, float_slots: tuple, int_slots: tuple) -> tuple[np.ndarray, np.ndarray]:
    """The named ``arrays`` in two buffers: floats (float64) and ints (int64, led by a
    header of (offset, d0, d1, d2) per slot, floats' slots first; shapes padded with 1)."""
    header = np.zeros(4 * (len(float_slots) + len(int_slots)), np.int64)
    floats, ints = [], []
    used_f, used_i = 0, len(header)
    for slot, name in enumerate(float_slots + int_slots):
        array = np.asarray(arrays[name])
        if array.ndim > 3:
            raise ValueError(f"pack: slot {name!r}: expected at most 3 dimensions, got shape {array.shape}")
        dims = list(array.shape) + [1] * (3 - array.ndim)
        is_float = slot < len(float_slots)
        header[4 * slot: 4 * slot + 4] = [used_f if is_float else used_i, *dims]
        if is_float:
            floats.append(np.asarray(array, float).ravel())
            used_f += array.size
        else:
            ints.append(np.asarray(array, np.int64).ravel())
            used_i += array.size
    return np.concatenate(floats + [np.zeros(1)]), np.concatenate([header, *ints])
