"""Relation recognisers (the paper's section 3.7): ``f(a, b, params) -> bool`` for two features.

They compare positions and boxes (and, for ``touching``, the points):

- ``below(a, b)``: a's centre is under b's box (within its footprint) and lower than its bottom.
- ``above(a, b)``: a's centre is over b's box (within its footprint) and higher than its top.
- ``inside(a, b)``: the boxes interpenetrate along each of b's axes by at least
  ``inside_overlap`` of the thinner one, and a is the smaller: a peg through a hole.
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
    floor = params.min_extent_m
    a_ext, b_ext = np.maximum(a.bbox.extents, floor), np.maximum(b.bbox.extents, floor)
    if np.prod(a_ext) >= np.prod(b_ext):
        return False
    corners = b.bbox.local(_corners(a.center, a.bbox.rotation, a_ext))
    a_low, a_high = corners.min(axis=0), corners.max(axis=0)
    overlap = np.minimum(a_high, b_ext / 2) - np.maximum(a_low, -b_ext / 2)
    thinner = np.minimum(a_high - a_low, b_ext)
    return bool(np.all(overlap >= params.inside_overlap * thinner))


def _corners(centre, rotation, extents) -> np.ndarray:
    signs = np.array([[i, j, k] for i in (-0.5, 0.5) for j in (-0.5, 0.5) for k in (-0.5, 0.5)])
    return centre + (signs * extents) @ rotation.T


def touching(a: Entity, b: Entity, params: PerceptionParams) -> bool:
    if len(a.points) == 0 or len(b.points) == 0:
        return False
    distance, _ = cKDTree(b.points).query(a.points, k=1, distance_upper_bound=params.touch_m)
    return bool(np.isfinite(distance).any())
