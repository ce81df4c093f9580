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

Tables depend on the unplanned joints too, but only on those between the pair's two links
(the fingers' opening for a finger and the wrist; nothing for the wrist and the elbow), so
they are kept per robot, pair and the state of those joints, in memory for the process and
on disk between processes (``table_store``; built at a canonical configuration, so a table
read from disk is the table a build would make). A
prismatic joint's state is keyed in steps of ``PRISMATIC_STEP_M``: a table built at one
opening serves every opening in the same step, its bound lowered by that step (no point of
the pair moves relative to the other by more than the joint's travel). Keyed on every
unplanned joint to 1e-9, as before, each grasp's finger opening rebuilt all 11 Panda tables
(15 times in ``make demo``: about a third of the demo's CPU time).
"""

from __future__ import annotations

import contextlib
import itertools

import numpy as np
import pybullet as p

from motion.spheres import table_store

CAP_M = 0.1  # distances are measured up to this; beyond it a cell stores CAP_M
STEPS = {1: 400, 2: 64}  # grid points per joint for tables over one or two joints
PRISMATIC_STEP_M = 0.001  # an unplanned prismatic joint (a finger) between the pair is keyed in these steps

_CACHE: dict = {}


class PairTable:
    """The signed distance of a link pair on a grid over ``columns`` (planned joint columns):
    ``values`` at the grid points (capped at ``CAP_M``), ``rates`` (metres per radian of each
    column: how fast the pair may approach), and ``bound``, a lower bound anywhere in each
    grid point's cell (its value less half a cell's motion)."""

    def __init__(self, columns: np.ndarray, lower: np.ndarray, step: np.ndarray, values: np.ndarray,
                 rates: np.ndarray, slack_m: float = 0.0):
        self.columns, self.lower, self.step, self.values = columns, lower, step, values
        self.rates = np.asarray(rates, float)
        self.slack_m = float(slack_m)  # how far unplanned joints may have moved the pair since (keyed in steps)
        self.bound = values - float(np.sum(self.rates * step / 2)) - self.slack_m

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
                lower: np.ndarray, upper: np.ndarray, state: tuple = (), slack_m: float = 0.0) -> PairTable:
    """Tabulate PyBullet's distance of ``link_a``/``link_b`` over the planned joint ``columns``;
    ``rates[j]`` bounds the pair's relative motion per radian of column ``j``; ``slack_m`` is
    taken off the bound (the unplanned joints' motion the table's key allows).

    Built at a canonical configuration, not the current one: the other planned joints at the
    middle of their limits (they do not move the pair apart) and the unplanned joints between
    the pair at their key ``state`` (a prismatic joint at its step's start), so a table is a
    function of its key alone (``table_store`` keeps it between processes). Every joint of the
    robot is put back exactly (position and velocity): building a table leaves the live
    simulation as it was, so a run is the same whether a table was built or read."""
    steps = STEPS[len(columns)]
    grids, step = _grid(columns, lower, upper)
    body, client, joints = checker.body, checker.client, list(checker.joints)
    values = np.empty([steps] * len(columns))
    q = (np.asarray(lower, float) + np.asarray(upper, float)) / 2.0
    with _joints_restored(client, body):
        for joint, value in _canonical(client, body, state):
            p.resetJointState(body, joint, value, physicsClientId=client)
        for index in itertools.product(range(steps), repeat=len(columns)):
            for k, c in enumerate(columns):
                q[c] = grids[k][index[k]]
            p.resetJointStatesMultiDof(body, joints, [[float(v)] for v in q], physicsClientId=client)
            points = p.getClosestPoints(body, body, CAP_M, linkIndexA=link_a, linkIndexB=link_b, physicsClientId=client)
            values[index] = min([pt[8] for pt in points] + [CAP_M])
    # a capped value is a lower bound too: the distance there is >= CAP_M
    return PairTable(np.array(columns), np.array([g[0] for g in grids]), step, values, rates[columns], slack_m)


def _grid(columns: list[int], lower: np.ndarray, upper: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
    """Each tabulated column's grid points, and the grid's step per column."""
    grids = [np.linspace(lower[c], upper[c], STEPS[len(columns)]) for c in columns]
    return grids, np.array([g[1] - g[0] for g in grids])


@contextlib.contextmanager
def _joints_restored(client: int, body: int):
    """Every joint of ``body`` back at its position and velocity on exit."""
    joints = range(p.getNumJoints(body, physicsClientId=client))
    states = [p.getJointState(body, j, physicsClientId=client)[:2] for j in joints]
    try:
        yield
    finally:
        for joint, (position, velocity) in zip(joints, states):
            p.resetJointState(body, joint, position, velocity, physicsClientId=client)


def _canonical(client: int, body: int, state: tuple) -> list[tuple[int, float]]:
    """The joint positions a key ``state`` (``unplanned_key``) stands for: a prismatic joint at
    the start of its step, any other at its keyed value."""
    canonical = []
    for joint, value in state:
        prismatic = p.getJointInfo(body, joint, physicsClientId=client)[2] == p.JOINT_PRISMATIC
        canonical.append((joint, value * PRISMATIC_STEP_M if prismatic else float(value)))
    return canonical


def between(client: int, body: int, link_a: int, link_b: int) -> list[int]:
    """The joints on the kinematic path between two links of ``body`` (a joint's index is its
    child link's): those whose motion can move the two apart."""
    def chain(link: int) -> list[int]:
        links = []
        while link != -1:
            links.append(link)
            link = p.getJointInfo(body, link, physicsClientId=client)[16]
        return links

    up_a, up_b = chain(link_a), chain(link_b)
    return sorted(set(up_a) ^ set(up_b))


def unplanned_key(client: int, body: int, joints, link_a: int, link_b: int) -> tuple[tuple, float]:
    """(the key of the unplanned, unfixed joints between ``link_a`` and ``link_b``, the slack it allows):
    a prismatic joint's position in steps of ``PRISMATIC_STEP_M`` (slack one step each), any
    other joint's to 1e-9 (no slack)."""
    key, slack = [], 0.0
    for joint in between(client, body, link_a, link_b):
        kind = p.getJointInfo(body, joint, physicsClientId=client)[2]
        if joint in joints or kind == p.JOINT_FIXED:
            continue
        value = p.getJointState(body, joint, physicsClientId=client)[0]
        if kind == p.JOINT_PRISMATIC:
            key.append((joint, int(np.floor(value / PRISMATIC_STEP_M))))
            slack += PRISMATIC_STEP_M
        else:
            key.append((joint, round(value, 9)))
    return tuple(key), slack


def pair_table(checker, key: tuple, link_a: int, link_b: int, columns: list[int], rates: np.ndarray,
               lower: np.ndarray, upper: np.ndarray, slack_m: float = 0.0) -> PairTable:
    """The table of ``key`` (robot, pair, planned joints, ``unplanned_key`` state, last): from
    memory, else from the disk store (``table_store``), else built and stored."""
    if key not in _CACHE:
        state = key[-1]
        name = table_store.table_name(table_store.robot_signature(checker.client, checker.body), key, columns,
                                      lower, upper, (CAP_M, STEPS[len(columns)], PRISMATIC_STEP_M))
        values = table_store.load(name, (STEPS[len(columns)],) * len(columns))
        if values is None:
            table = build_table(checker, link_a, link_b, columns, rates, lower, upper, state, slack_m=slack_m)
            table_store.save(name, table.values)
        else:
            grids, step = _grid(columns, lower, upper)
            table = PairTable(np.array(columns), np.array([g[0] for g in grids]), step, values,
                              np.asarray(rates)[columns], slack_m)
        _CACHE[key] = table
    return _CACHE[key]
