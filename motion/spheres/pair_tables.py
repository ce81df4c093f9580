"""Exact distance tables for self-collision pairs that one or two planned joints move apart.

Spheres that contain a link bulge out of it; two links that pass within a centimetre of
each other by design (the Panda's wrist: ``panda_link5`` and ``panda_link7``) then overlap
in nearly every configuration, and a sphere test would raise a false alarm every time.
But such a pair's relative pose depends only on the planned joints between them (one or
two), so PyBullet's distance can be tabulated once on a grid over those joints. The table
is read conservatively with the Lipschitz bound of the pair (``certify.motion_bounds``: no
point of one link moves relative to the other by more than ``sum_j radius_j * |dq_j|``):
between grid points the distance is at least a grid point's distance less that motion
(``table_lookup.table_value``; ``PairTable.bound``: less half a cell's motion, anywhere in the cell).

Tables depend on the unplanned joints too (the fingers' opening), so they are kept per
robot, pair and unplanned state, in memory for the process.
"""

from __future__ import annotations

import itertools

import numpy as np
import pybullet as p

CAP_M = 0.1  # distances are measured up to this; beyond it a cell stores CAP_M
STEPS = {1: 400, 2: 64}  # grid points per joint for tables over one or two joints

_CACHE: dict = {}


class PairTable:
    """The signed distance of a link pair on a grid over ``columns`` (planned joint columns):
    ``values`` at the grid points (capped at ``CAP_M``), ``rates`` (metres per radian of each
    column: how fast the pair may approach), and ``bound``, a lower bound anywhere in each
    grid point's cell (its value less half a cell's motion)."""

    def __init__(self, columns: np.ndarray, lower: np.ndarray, step: np.ndarray, values: np.ndarray,
                 rates: np.ndarray):
        self.columns, self.lower, self.step, self.values = columns, lower, step, values
        self.rates = np.asarray(rates, float)
        self.bound = values - float(np.sum(self.rates * step / 2))

    def lower_bound(self, q: np.ndarray) -> np.ndarray:
        """(N,) lower bounds of the pair's distance at configurations ``q`` (N, F)."""
        index = np.rint((q[:, self.columns] - self.lower) / self.step).astype(int)
        index = np.clip(index, 0, np.array(self.bound.shape) - 1)
        return self.bound[tuple(index.T)]


class StackedTables:
    """Tables over the same grid looked up at once (one index computation for all pairs)."""

    def __init__(self, tables: list[PairTable]):
        first = tables[0]
        self.columns, self.lower, self.step = first.columns, first.lower, first.step
        self.bound = np.stack([t.bound for t in tables], axis=-1)  # (..grid.., T)
        self._last = np.array(first.bound.shape) - 1

    def lower_bounds(self, q: np.ndarray) -> np.ndarray:
        """(N, T) lower bounds of the stacked pairs' distances at configurations ``q`` (N, F)."""
        index = np.rint((q[:, self.columns] - self.lower) / self.step).astype(int)
        index = np.minimum(np.maximum(index, 0), self._last)
        return self.bound[tuple(index.T)]


def stack_tables(tables: list[PairTable]) -> list[tuple[list[int], StackedTables]]:
    """Group tables by grid: [(positions in ``tables``, stacked)], so one lookup serves each group."""
    groups: dict = {}
    for k, table in enumerate(tables):
        key = (tuple(table.columns), tuple(table.lower), tuple(table.step), table.bound.shape)
        groups.setdefault(key, []).append(k)
    return [(positions, StackedTables([tables[k] for k in positions])) for positions in groups.values()]


def build_table(checker, link_a: int, link_b: int, columns: list[int], rates: np.ndarray,
                lower: np.ndarray, upper: np.ndarray, q_ref: np.ndarray) -> PairTable:
    """Tabulate PyBullet's distance of ``link_a``/``link_b`` over the planned joint ``columns``
    (the other planned joints at ``q_ref``: they do not move the pair apart); ``rates[j]``
    bounds the pair's relative motion per radian of column ``j``."""
    steps = STEPS[len(columns)]
    grids = [np.linspace(lower[c], upper[c], steps) for c in columns]
    step = np.array([g[1] - g[0] for g in grids])
    body, client = checker.body, checker.client
    values = np.empty([steps] * len(columns))
    q = np.array(q_ref, float)
    for index in itertools.product(range(steps), repeat=len(columns)):
        for k, c in enumerate(columns):
            q[c] = grids[k][index[k]]
        checker.set_configuration(q)
        points = p.getClosestPoints(body, body, CAP_M, linkIndexA=link_a, linkIndexB=link_b, physicsClientId=client)
        values[index] = min([pt[8] for pt in points] + [CAP_M])
    # a capped value is a lower bound too: the distance there is >= CAP_M
    return PairTable(np.array(columns), np.array([g[0] for g in grids]), step, values, rates[columns])


def pair_table(checker, key: tuple, *args) -> PairTable:
    """``build_table`` once per ``key`` (robot, pair, joints, unplanned state) in this process."""
    if key not in _CACHE:
        _CACHE[key] = build_table(checker, *args)
    return _CACHE[key]
