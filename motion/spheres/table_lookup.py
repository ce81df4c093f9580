"""A distance table's lower bound at a configuration, compiled (``pair_tables``, ``sphere_kernel``).

A table holds PyBullet's distance of one link pair at the points of a grid over the one or
two planned joints that move the pair apart. Between grid points the distance changes by
at most the pair's approach rate times the joint motion (``certify.motion_bounds``), so
from each corner of the cell a configuration lies in, the corner's distance less that
motion is a lower bound; the largest is taken.
"""

from __future__ import annotations

import math

from motion.spheres.numba_cache import compiled

__all__ = ["table_value"]


@compiled
def table_value(q, t, columns, shape, offset, values, lower, step, rate) -> float:
    """Table ``t``'s lower bound of its pair's distance at ``q``: from each corner of the grid
    cell ``q`` lies in, PyBullet's distance there less the most the pair can move between
    that corner and ``q`` (``rate`` metres per grid step along each axis); the largest.
    Nearest a corner this is tighter than that corner's value less half a cell's motion."""
    k0, u0 = _cell(q, 2 * t, columns, shape, lower, step)
    k1, u1 = _cell(q, 2 * t + 1, columns, shape, lower, step)
    width, first = shape[2 * t + 1], offset[t]
    best = -1e9
    for a in range(2 if columns[2 * t] >= 0 else 1):
        for b in range(2 if columns[2 * t + 1] >= 0 else 1):
            value = (values[first + (k0 + a) * width + k1 + b] - rate[2 * t] * abs(u0 - a)
                     - rate[2 * t + 1] * abs(u1 - b))
            best = max(best, value)
    return best


@compiled
def _cell(q, axis, columns, shape, lower, step):
    """(the first grid index of ``q``'s cell along one table axis, ``q``'s offset from it in
    grid steps); (0, 0.0) for an unused axis."""
    column = columns[axis]
    if column < 0:
        return 0, 0.0
    u = (q[column] - lower[axis]) / step[axis]
    k = min(max(int(math.floor(u)), 0), max(shape[axis] - 2, 0))
    return k, u - k
