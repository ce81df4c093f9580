"""Feature recognisers (the paper's section 3.6): each takes an object and returns its features.

A recogniser is ``f(obj: Entity, params) -> list[Entity]``, registered by name in
``perception.registry``. Geometry only: no class, id or world knowledge.

- ``mass_center``: the centroid of the object's surface points (down-sampled evenly).
- ``surface``: an upward face at the object's top, large and filled enough to stand on.
- ``base``: the object's bottom, its footprint at its lowest points.
- ``hole``: an aperture, closed or nearly (the paper's functional hole): empty cells of
  the object's silhouette along one of its principal axes that the border cannot reach.
- ``peg``: a thin part that sticks out of the object's dominant plane.
"""

from __future__ import annotations

import numpy as np
import open3d as o3d
from scipy import ndimage
from scipy.spatial import ConvexHull, QhullError

from perception.cloud import to_open3d
from perception.entity import BBox, Entity, principal_rotation
from perception.params import PerceptionParams
from perception.segment import clusters


def _feature(kind: str, obj: Entity, n: int, bbox: BBox, points: np.ndarray, **attributes) -> Entity:
    return Entity(kind, f"{obj.id}.{kind}{n}", bbox, np.asarray(points, float), parent=obj.id, attributes=attributes)


def mass_center(obj: Entity, params: PerceptionParams) -> list[Entity]:
    """The centroid of the object's (voxel-evened) surface points: a frame or a hanger is as
    heavy as its bars, wherever its box's middle is."""
    centre = obj.points.mean(axis=0)
    return [_feature("mass_center", obj, 0, BBox(centre, obj.bbox.rotation, np.zeros(3)), centre[None, :])]


def surface(obj: Entity, params: PerceptionParams) -> list[Entity]:
    """The top face, if it is horizontal, at least ``surface_min_side_m`` on each side and filled."""
    points = obj.points
    top = points[:, 2].max()
    band = points[:, 2] >= top - params.surface_band_m
    if obj.normals is not None:
        band &= np.abs(obj.normals[:, 2]) >= params.surface_min_up
    patch = points[band]
    if len(patch) < 10:
        return []
    box = BBox.fit(patch, obj.bbox.rotation)
    if min(box.extents[:2]) < params.surface_min_side_m:
        return []
    # how much of the patch's outline the points cover: a mug's rim is a ring, a lid is full
    cells = np.floor(patch[:, :2] / params.voxel_m).astype(int)
    try:
        outline = ConvexHull(patch[:, :2]).volume          # the 2-D hull's area
    except QhullError:                                    # all points on a line: no area
        return []
    fill = min(1.0, len({tuple(c) for c in cells}) * params.voxel_m ** 2 / max(outline, 1e-9))
    if fill < params.surface_min_fill:
        return []
    centre = box.center.copy()
    centre[2] = float(np.median(patch[:, 2]))
    return [_feature("surface", obj, 0, BBox(centre, box.rotation, np.array([*box.extents[:2], 0.0])), patch,
                     area_m2=round(float(box.extents[0] * box.extents[1]), 5), fill=round(float(fill), 3))]


def base(obj: Entity, params: PerceptionParams) -> list[Entity]:
    """The footprint at the object's lowest points (what it stands on)."""
    points = obj.points
    bottom = points[:, 2].min()
    lowest = points[points[:, 2] <= bottom + params.base_band_m]
    # the lowest points' own footprint (along the object's axes), not the object's: a strip
    # on a wall stands on its bottom edge, not under the pegs sticking out above it
    box = BBox.fit(lowest, obj.bbox.rotation)
    centre = box.center.copy()
    centre[2] = bottom
    extents = np.array([box.extents[0], box.extents[1], 0.0])
    return [_feature("base", obj, 0, BBox(centre, obj.bbox.rotation, extents), lowest,
                     area_m2=round(float(extents[0] * extents[1]), 5))]


def hole(obj: Entity, params: PerceptionParams) -> list[Entity]:
    """Apertures seen along each principal axis of the object; one per place (the larger kept)."""
    rotation = principal_rotation(obj.points)
    found: list[tuple[float, BBox, np.ndarray, int]] = []
    for axis in range(3):
        found.extend((*hole, axis) for hole in _holes_along(obj.points, rotation, axis, params))
    kept: list[tuple[float, BBox, np.ndarray, int]] = []
    for area, box, rim, axis in sorted(found, key=lambda f: -f[0]):
        if all(np.linalg.norm(box.center - other[1].center) > max(min(other[1].extents), 0.02) for other in kept):
            kept.append((area, box, rim, axis))
    # ``normal``: the axis the aperture was seen through (what passes through it goes along it)
    return [_feature("hole", obj, n, box, rim, area_m2=round(area, 5),
                     normal=[round(float(v), 4) for v in rotation[:, axis]])
            for n, (area, box, rim, axis) in enumerate(kept)]


def _holes_along(points: np.ndarray, rotation: np.ndarray, axis: int, params: PerceptionParams):
    """Enclosed empty regions of the silhouette projected along ``rotation[:, axis]``."""
    in_plane = [a for a in range(3) if a != axis]
    local = (points - points.mean(axis=0)) @ rotation
    uv = local[:, in_plane]
    cell = params.hole_cell_m
    low = uv.min(axis=0) - 2 * cell
    index = np.floor((uv - low) / cell).astype(int)
    shape = tuple(index.max(axis=0) + 3)
    grid = np.zeros(shape, bool)
    grid[index[:, 0], index[:, 1]] = True
    if params.hole_closing_cells > 0:
        grid = ndimage.binary_closing(grid, iterations=params.hole_closing_cells, border_value=0)
    labels, count = ndimage.label(~grid)
    border = set(np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])))
    results = []
    for label in range(1, count + 1):
        if label in border:
            continue
        cells = np.argwhere(labels == label)
        area = len(cells) * cell * cell
        if area < params.hole_min_area_m2:
            continue
        centre_uv = low + (cells.mean(axis=0) + 0.5) * cell
        # the rim lies inside the first occupied cell past the last empty one: half a cell out
        # on each side (the empty cells alone are short of the aperture by a cell)
        extent_uv = (cells.max(axis=0) - cells.min(axis=0) + 2) * cell
        near = np.all(np.abs(uv - centre_uv) <= extent_uv / 2 + 2 * cell, axis=1)
        depth = local[near, axis]
        centre_local = np.zeros(3)
        centre_local[in_plane] = centre_uv
        centre_local[axis] = (depth.min() + depth.max()) / 2
        extents = np.zeros(3)
        extents[in_plane] = extent_uv
        extents[axis] = depth.max() - depth.min()
        centre = points.mean(axis=0) + rotation @ centre_local
        results.append((float(area), BBox(centre, rotation, extents), points[near]))
    return results


def peg(obj: Entity, params: PerceptionParams) -> list[Entity]:
    """Thin parts sticking out of one of the object's largest planes, at least
    ``peg_min_length_m`` long (the first of up to three planes that has any)."""
    o3d.utility.random.seed(params.seed)
    remaining = np.asarray(obj.points, float)
    for _ in range(3):
        if len(remaining) < 30:
            return []
        model, inliers = to_open3d(remaining).segment_plane(params.peg_plane_distance_m, 3, params.plane_iterations)
        pegs = _pegs_off_plane(obj, np.asarray(model, float), params)
        if pegs:
            return pegs
        remaining = np.delete(remaining, inliers, axis=0)
    return []


def _pegs_off_plane(obj: Entity, model: np.ndarray, params: PerceptionParams) -> list[Entity]:
    normal, d = model[:3], float(model[3])
    offset = obj.points @ normal + d
    # pegs may stand out on either side of the plane; each cluster is judged on its own side
    outside = np.abs(offset) > params.peg_plane_distance_m * 2
    out, out_offset = obj.points[outside], offset[outside]
    pegs = []
    for index in clusters(out, PerceptionParams(cluster_eps_m=params.cluster_eps_m,
                                                cluster_min_points=4, min_object_points=params.peg_min_points)):
        part, side = out[index], np.sign(np.median(out_offset[index]))
        length = float(np.abs(out_offset[index]).max())
        across = part - np.outer(part @ normal, normal)
        width = float(np.max(np.ptp(across @ principal_rotation(across)[:, :2], axis=0)))
        if length < params.peg_min_length_m or width > params.peg_max_width_m:
            continue
        pegs.append(_feature("peg", obj, len(pegs), BBox.fit(part, _frame_along(normal * side)), part,
                             length_m=round(length, 4)))
    return pegs


def _frame_along(direction: np.ndarray) -> np.ndarray:
    """A rotation whose x axis is ``direction`` and whose z axis is as near world z as it can be."""
    x = direction / np.linalg.norm(direction)
    helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    y = np.cross(helper, x)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])
