"""Relation recognisers (the paper's section 3.7): ``f(a, b, params) -> bool`` for two features.

They compare positions and boxes (and, for ``touching``, the points):

- ``below(a, b)``: a's centre is under b's box (within its footprint) and lower than its bottom.
- ``above(a, b)``: a's centre is over b's box (within its footprint) and higher than its top.
- ``inside(a, b)``: a's centre lies within b's cross-section (with the footprint's slack,
  ``relation_margin_m``) and a meets b along b's thinnest axis: a peg through a hole.
- ``touching(a, b)``: their closest points are within ``touch_m``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from perception.entity import Entity
from perception.params import PerceptionParams


def _over_footprint(a: Entity, b: Entity, params: PerceptionParams) -> bool:
    low, high = b.bbox.world_bounds()
    margin = params.relation_margin_m
    x, y = a.center[:2]
    return bool(low[0] - margin <= x <= high[0] + margin and low[1] - margin <= y <= high[1] + margin)


def below(a: Entity, b: Entity, params: PerceptionParams) -> bool:
    low, _ = b.bbox.world_bounds()
    return bool(a.center[2] < low[2] - params.relation_margin_m) and _over_footprint(a, b, params)


def above(a: Entity, b: Entity, params: PerceptionParams) -> bool:
    _, high = b.bbox.world_bounds()
    return bool(a.center[2] > high[2] + params.relation_margin_m) and _over_footprint(a, b, params)


def inside(a: Entity, b: Entity, params: PerceptionParams) -> bool:
    """a's centre lies within b's cross-section (b's two larger axes, give or take
    ``relation_margin_m``, as ``above`` and ``below`` take a footprint) and a's box meets b's
    along b's thinnest axis: a peg through a hole, or a thing within a box. A peg resting on
    the top edge of an aperture has its centre a peg's half width inside it, about what
    perception's cells and a peg's tip make of the two."""
    floor = params.min_extent_m
    if b.bbox.extents.min() < floor:     # a flat feature (a surface, a base, a point) holds nothing
        return False
    a_ext, b_ext = np.maximum(a.bbox.extents, floor), b.bbox.extents
    centre = b.bbox.local(a.center[None, :])[0]
    corners = b.bbox.local(_corners(a.center, a.bbox.rotation, a_ext))
    thin = int(np.argmin(b_ext))
    for axis in range(3):
        if axis == thin:
            if corners[:, axis].max() < -b_ext[axis] / 2 or corners[:, axis].min() > b_ext[axis] / 2:
                return False
        elif abs(centre[axis]) > b_ext[axis] / 2 + params.relation_margin_m:
            return False
    return True


def _corners(centre, rotation, extents) -> np.ndarray:
    signs = np.array([[i, j, k] for i in (-0.5, 0.5) for j in (-0.5, 0.5) for k in (-0.5, 0.5)])
    return centre + (signs * extents) @ rotation.T


def touching(a: Entity, b: Entity, params: PerceptionParams) -> bool:
    if len(a.points) == 0 or len(b.points) == 0:
        return False
    distance, _ = cKDTree(b.points).query(a.points, k=1, distance_upper_bound=params.touch_m)
    return bool(np.isfinite(distance).any())
