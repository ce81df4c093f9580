"""Certified collision-free edges: conservative advancement along straight joint-space segments.

A discrete check every few hundredths of a radian can step over a thin board edge; a
certificate cannot. Along a segment ``qa -> qb`` no point of a body moved by the planned
joints travels farther than ``sum_j radius_j * |dq_j|`` (``MotionBounds``: ``radius_j``
bounds the distance from joint ``j``'s axis to any point of that body, for every
configuration, from the kinematic chain). So at a configuration with clearance ``d`` the
segment may advance by the largest fraction whose bound stays below ``d - margin``: every
configuration in that stretch is then at least ``margin`` away, with no fixed resolution.
The stretch extends on both sides of the configuration, so the next one is probed a little
beyond what is covered (``certify_lookahead_fraction``) and, when its stretch does not
reach back, the gap is advanced into from its start. This repeats until ``qb`` or until
the clearance drops to ``margin + eps`` (the edge is refused, ``stuck_at`` says where). Each probe counts as one
validity check in ``checker.checks``: certification is work, and it is counted like work.

Distances: PyBullet's (``CollisionChecker.clearance``: 1.5-3 ms a query near the shelf),
or, given ``bounds`` (``motion.spheres.bounds``, what the planner passes with the
sphere model), lower bounds from spheres and hulls in one compiled call, with PyBullet
asked only for the bodies and pairs those leave within ``certify_bound_slack_m`` of their
margin. The tunables (``certify_*``) are fields of ``motion.params.MotionParams``.

Margins: ``margin_m`` (``certify_margin_m`` of the planner, default 0.0: prove only that
nothing penetrates) is the clearance the robot and the held object keep from obstacles
everywhere along the edge; the checker's own ``margin``/``held_margin`` apply when larger.
Self-collision pairs need only no penetration (the checker uses no margin for them).
"""

from __future__ import annotations

import contextlib

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import pybullet as p

from motion.collision import CollisionChecker
from motion.params import DEFAULT, MotionParams

__all__ = ["CertifiedEdge", "CertifiedPath", "MotionBounds", "certify_edge", "certify_path", "clearance",
           "motion_bounds"]

#: the default of ``MotionParams.certify_eps_m`` (the clearance beyond the margin below which
#: advancement stops: the edge is not certified), kept under the name other packages import
EPS_M = DEFAULT.certify_eps_m

HELD = None  # the key of the held object among the bodies of ``MotionBounds``


@dataclass(frozen=True)
class MotionBounds:
    """Per-body Lipschitz bounds: body ``k`` (a robot link, or ``HELD``) moves at most
    ``radius[k] @ |dq|`` metres for a joint step ``dq``; ``moved[k]`` marks the planned
    joints between the root and the body (the ones that move it)."""

    keys: tuple
    radius: np.ndarray  # (bodies, joints)
    moved: np.ndarray  # (bodies, joints) bool

    def row(self, key) -> int:
        return self.keys.index(key)

    def pair_radius(self, a, b) -> np.ndarray:
        """Bound on the relative motion of two bodies: only the joints between them count."""
        i, j = self.row(a), self.row(b)
        only_a, only_b = self.moved[i] & ~self.moved[j], self.moved[j] & ~self.moved[i]
        return self.radius[i] * only_a + self.radius[j] * only_b

    def pair_moved(self, a, b) -> np.ndarray:
        """The joints that move one of two bodies and not the other."""
        return self.moved[self.row(a)] ^ self.moved[self.row(b)]


@contextlib.contextmanager
def _canonical_pose(client: int, body: int, infos: dict):
    """Every joint of ``body`` at 0 (clipped into its limits), restored after. The bounds
    below read world-aligned AABBs, whose size depends on the links' orientation: measured
    at one fixed pose they are the same for every query, whatever the robot did before
    (measured at the current pose, a query's check count depended on the queries before it)."""
    joints = [j for j, info in infos.items() if info[2] != p.JOINT_FIXED]
    saved = p.getJointStates(body, joints, physicsClientId=client)
    for j in joints:
        lower, upper = infos[j][8], infos[j][9]
        p.resetJointState(body, j, float(np.clip(0.0, lower, upper)) if lower <= upper else 0.0,
                          physicsClientId=client)
    try:
        yield
    finally:
        for j, state in zip(joints, saved):
            p.resetJointState(body, j, state[0], state[1], physicsClientId=client)


def motion_bounds(checker: CollisionChecker) -> MotionBounds:
    """The checker's ``MotionBounds``, computed once per checker (body, joints, held object).

    For a revolute joint ``j`` and a body ``L`` it moves: the sum of the distances between
    consecutive link-frame origins from ``j`` down to ``L`` (constant: each is fixed in a
    link's frame; a planned prismatic joint on the way adds its travel), plus the largest
    distance from ``L``'s frame origin to a corner of its collision AABB (rigid, so valid at
    every configuration). A prismatic joint moves every point by ``|dq|`` (radius 1).
    """
    cached = getattr(checker, "_motion_bounds", None)
    if cached is not None:
        return cached
    client, body, joints = checker.client, checker.body, checker.joints
    infos = {j: p.getJointInfo(body, j, physicsClientId=client) for j in range(p.getNumJoints(body, physicsClientId=client))}
    parent = {j: info[16] for j, info in infos.items()}
    prismatic = {j for j, info in infos.items() if info[2] == p.JOINT_PRISMATIC}
    with checker.preserved_state(), _canonical_pose(client, body, infos):
        checker.set_configuration(checker.configuration())  # places the held object
        origin = {j: np.asarray(p.getLinkState(body, j, computeForwardKinematics=True, physicsClientId=client)[4])
                  for j in infos}

        def reach(aabb, centre) -> float:
            lo, hi = np.asarray(aabb[0]), np.asarray(aabb[1])
            corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
            return float(np.max(np.linalg.norm(corners - centre, axis=1)))

        ends = {link: (link, reach(p.getAABB(body, link, physicsClientId=client), origin[link]))
                for link in checker.links if link != -1}
        if checker.held is not None:
            held_aabb = p.getAABB(checker.held.body, -1, physicsClientId=client)
            ends[HELD] = (checker.held.link, reach(held_aabb, origin[checker.held.link]))
    lower_upper = {j: (infos[j][8], infos[j][9]) for j in prismatic}
    keys = [-1] if -1 in checker.links else []
    keys += list(ends)
    radius = np.zeros((len(keys), len(joints)))
    moved = np.zeros((len(keys), len(joints)), bool)
    for row, key in enumerate(keys):
        if key == -1:
            continue
        link, extent = ends[key]
        length, k = 0.0, link
        chain = {}  # planned joint on the path -> chain length from it down to the body
        while k != -1:
            chain[k] = length
            step = float(np.linalg.norm(origin[k] - origin[parent[k]])) if parent[k] != -1 else 0.0
            if k in prismatic and k in joints:
                lo, hi = lower_upper[k]
                step += abs(hi - lo)
            length += step
            k = parent[k]
        for col, joint in enumerate(joints):
            if joint in chain:
                moved[row, col] = True
                radius[row, col] = 1.0 if joint in prismatic else chain[joint] + extent
    bounds = MotionBounds(tuple(keys), radius, moved)
    checker._motion_bounds = bounds
    return bounds


def clearance(checker: CollisionChecker, q: Sequence[float], cap: float) -> float:
    """The smallest signed distance (robot and held object to obstacles, checked self
    pairs) at ``q``, capped at ``cap`` metres; one validity check."""
    return checker.clearance(q, cap).minimum


@dataclass
class CertifiedEdge:
    """Whether ``qa -> qb`` is proven free; when not, where advancement got stuck and what was near."""

    certified: bool
    checks: int
    stuck_at: np.ndarray | None = None
    min_clearance_m: float = float("inf")
    blocking: frozenset[int] = frozenset()  # obstacle ids (the robot's id: itself) nearest when stuck
    reason: str = ""  # "", "clearance", "steps" or "budget"


def certify_edge(checker: CollisionChecker, qa: Sequence[float], qb: Sequence[float], *, margin_m: float = 0.0,
                 max_checks: int | None = None, cap_m: float | None = None, eps_m: float | None = None,
                 max_steps: int | None = None, bounds=None, params: MotionParams = DEFAULT) -> CertifiedEdge:
    """Prove the straight segment ``qa -> qb`` keeps ``margin_m`` from every obstacle (and
    the checked self pairs apart) by conservative advancement; ``max_checks`` bounds the
    checks it may spend (then ``reason`` is "budget"). ``cap_m``, ``eps_m`` and ``max_steps``
    left at None are ``params.certify_cap_m``, ``certify_eps_m`` and ``certify_max_steps``.

    ``bounds``: cheaper lower bounds of ``checker``'s distances (``sphere_bounds.SphereBounds``);
    a step is taken on them, except that a body or pair whose bound leaves less than
    ``params.certify_bound_slack_m`` of slack is measured by PyBullet, so an edge is refused
    (and its blocking obstacles named) on PyBullet's distances only."""
    cap_m = params.certify_cap_m if cap_m is None else cap_m
    eps_m = params.certify_eps_m if eps_m is None else eps_m
    max_steps = params.certify_max_steps if max_steps is None else max_steps
    slack_m, lookahead = params.certify_bound_slack_m, params.certify_lookahead_fraction
    qa, qb = np.asarray(qa, float), np.asarray(qb, float)
    motion = _EdgeMotion(checker, np.abs(qb - qa), margin_m, cap_m, eps_m)
    result = CertifiedEdge(False, 0)
    if not np.any(motion.dq > 0):
        result.certified = True
        return result
    sphere = motion.bound_rates(bounds, qb - qa) if bounds is not None else None

    def probe(t: float) -> float | None:
        """The half-width (in fractions of the edge) of the stretch around ``t`` proven free, or
        None when the edge ends here (refused at ``t``, or out of checks: ``result`` says)."""
        q = qa + t * (qb - qa)
        if max_checks is not None and result.checks >= max_checks:
            result.reason, result.stuck_at = "budget", q
            return None
        if result.checks >= max_steps:
            result.reason, result.stuck_at = "steps", q
            return None
        found = bounds.step(q, *sphere, motion.cap, eps_m, slack_m) if sphere is not None else None
        if found is None:  # no bounds here: PyBullet's distances of everything
            if sphere is not None:
                result.checks += 1  # the bounds were asked all the same
                if max_checks is not None and result.checks >= max_checks:
                    result.reason, result.stuck_at = "budget", q
                    return None
            report = checker.clearance(q, motion.cap)
            found = (*motion.advance(report), report.minimum)
        result.checks += 1
        step, stuck, nearest = found
        result.min_clearance_m = min(result.min_clearance_m, nearest)
        if stuck:
            result.reason, result.stuck_at, result.blocking = "clearance", q, frozenset(stuck - {None})
            return None
        return step

    # The bound at t holds on both sides of t: probe a little beyond what is covered, where
    # the next stretch should reach back to it (about half the probes where the clearance
    # changes slowly); where it does not, advance into the gap from its start as usual.
    covered, ahead = 0.0, 0.0
    while covered < 1.0:
        x = min(covered + ahead, 1.0)
        radius = probe(x)
        if radius is None:
            return result
        reach, last = covered, radius
        while reach < x - radius:
            last = probe(reach)
            if last is None:
                return result
            reach += last
        covered, ahead = max(reach, x + radius), lookahead * last
    result.certified = True
    return result


def _pair_radii(checker: CollisionChecker, bounds: MotionBounds) -> tuple:
    """The checked self pairs, their relative-motion bounds (pairs, joints) and the joints
    between them (pairs, joints), and the same for the held object against the links it may
    not touch; once per checker."""
    cached = getattr(checker, "_pair_radii", None)
    if cached is None or cached[0] is not bounds:
        pairs = list(checker.self_pairs)
        held_links = [] if checker.held is None else [link for link in checker.links
                                                      if link not in checker._held_touch and link in bounds.keys]
        width = len(bounds.radius[0]) if len(bounds.radius) else 0

        def stacked(rows: list) -> np.ndarray:
            return np.array(rows, float).reshape(len(rows), width)

        cached = checker._pair_radii = (
            bounds, pairs, stacked([bounds.pair_radius(*pair) for pair in pairs]),
            stacked([bounds.pair_moved(*pair) for pair in pairs]), held_links,
            stacked([bounds.pair_radius(HELD, link) for link in held_links]),
            stacked([bounds.pair_moved(HELD, link) for link in held_links]))
    return cached[1:]


class _EdgeMotion:
    """How fast each body and pair may approach along one edge, and the step a clearance report allows."""

    def __init__(self, checker: CollisionChecker, dq: np.ndarray, margin_m: float, cap_m: float, eps_m: float):
        bounds = motion_bounds(checker)
        self.checker, self.dq, self.keys, self.eps_m = checker, dq, bounds.keys, eps_m
        self.link_margin = max(float(margin_m), checker.margin)
        self.held_margin = max(float(margin_m), checker.held_margin)
        self.cap = max(self.link_margin, self.held_margin) + cap_m
        self.rates = bounds.radius @ dq
        self.turns = bounds.moved @ dq  # per body: the joint motion that moves it (W of ``motion_speed``)
        pairs, pair_radius, pair_moved, held_links, held_radius, held_moved = _pair_radii(checker, bounds)
        self.pair_rates = dict(zip(pairs, (pair_radius @ dq).tolist()))
        self.held_rates = dict(zip(held_links, (held_radius @ dq).tolist()))
        self.pair_turns = dict(zip(pairs, (pair_moved @ dq).tolist()))
        self.held_turns = dict(zip(held_links, (held_moved @ dq).tolist()))

    def bound_rates(self, bounds, dq: np.ndarray) -> tuple[np.ndarray, ...] | None:
        """(rates, margins, accels, dq) of ``bounds``' targets for this edge ``dq`` (signed), or
        None when its bounds do not apply; ``accels``: how fast a body's speed may change
        along the edge (``motion_speed``: 3 W R, W the motion of the joints that move it)."""
        targets = bounds.targets()
        checker = self.checker
        if targets is None or max(self.link_margin, self.held_margin) > max(checker.margin, checker.held_margin):
            return None  # the sphere model leaves out what is farther than the checker's margins
        rates, margins, accels = np.zeros(len(targets)), np.zeros(len(targets)), np.zeros(len(targets))
        for t, (kind, key) in enumerate(targets):
            if kind in ("links", "held"):
                row = self.keys.index(HELD if kind == "held" else key)
                rates[t], margins[t] = self.rates[row], self.held_margin if kind == "held" else self.link_margin
                accels[t] = 3.0 * self.turns[row] * self.rates[row]
            else:  # a pair: the joints between its bodies (``motion_speed``: W and R of the pair)
                rate_of, turns_of = (self.pair_rates, self.pair_turns) if kind == "pairs" else (self.held_rates,
                                                                                             self.held_turns)
                rates[t] = rate_of.get(key, 0.0)
                accels[t] = 3.0 * turns_of.get(key, 0.0) * rates[t]
        return rates, margins, accels, np.ascontiguousarray(dq, float)

    def advance(self, report) -> tuple[float, set]:
        """(the fraction of the edge the report proves free, the obstacles (the robot's id:
        itself) within ``eps_m`` beyond their margin)."""
        cap, eps_m = self.cap, self.eps_m
        step, stuck = np.inf, set()
        for row, key in enumerate(self.keys):
            rate = self.rates[row]
            if rate <= 0:
                continue
            if key is HELD:
                distance, obstacle = report.held if report.held is not None else (cap, None)
                slack = distance - self.held_margin
            else:
                distance, obstacle = report.links.get(key, (cap, None))
                slack = distance - self.link_margin
            if slack <= eps_m:
                stuck.add(obstacle)
            step = min(step, slack / rate)
        body = self.checker.body
        for pairs, rate_of in ((report.pairs, self.pair_rates), (report.held_links, self.held_rates)):
            for pair, rate in rate_of.items():
                if rate <= 0:
                    continue
                slack = pairs.get(pair, cap)
                if slack <= eps_m:
                    stuck.add(body)
                step = min(step, slack / rate)
        return step, stuck


@dataclass
class CertifiedPath:
    """Whether every edge of a vertex path is proven free; ``edge`` is the first refused one."""

    certified: bool
    checks: int = 0
    edge: int | None = None
    stuck_at: np.ndarray | None = None
    min_clearance_m: float = float("inf")
    blocking: frozenset[int] = frozenset()
    reason: str = ""
    edges: list[CertifiedEdge] = field(default_factory=list)


def certify_path(checker: CollisionChecker, vertices: Sequence[Sequence[float]], *, margin_m: float = 0.0,
                 max_checks: int | None = None, **options) -> CertifiedPath:
    """Certify every straight edge between consecutive ``vertices`` (stops at the first refused one)."""
    result = CertifiedPath(True)
    for index, (a, b) in enumerate(zip(vertices, vertices[1:])):
        left = None if max_checks is None else max_checks - result.checks
        edge = certify_edge(checker, a, b, margin_m=margin_m, max_checks=left, **options)
        result.edges.append(edge)
        result.checks += edge.checks
        result.min_clearance_m = min(result.min_clearance_m, edge.min_clearance_m)
        if not edge.certified:
            result.certified, result.edge, result.stuck_at = False, index, edge.stuck_at
            result.blocking, result.reason = edge.blocking, edge.reason
            return result
    return result
