"""Certified collision-free edges: conservative advancement along straight joint-space segments.

A discrete check every few hundredths of a radian can step over a thin board edge; a
certificate cannot. Along a segment ``qa -> qb`` no point of a body moved by the planned
joints travels farther than ``sum_j radius_j * |dq_j|`` (``MotionBounds``: ``radius_j``
bounds the distance from joint ``j``'s axis to any point of that body, for every
configuration, from the kinematic chain). So at a configuration with clearance ``d`` the
segment may advance by the largest fraction whose bound stays below ``d - margin``: every
configuration in that stretch is then at least ``margin`` away, with no fixed resolution.
Advancement repeats until ``qb`` or until the clearance drops to ``margin + eps`` (the
edge is refused, ``stuck_at`` says where). Each clearance query counts as one validity
check in ``checker.checks``: certification is work, and it is counted like work.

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

from planners.motion.collision import CollisionChecker

__all__ = ["CertifiedEdge", "CertifiedPath", "MotionBounds", "certify_edge", "certify_path", "clearance",
           "motion_bounds"]

#: Clearance below which (beyond the margin) advancement stops: the edge is not certified.
EPS_M = 1e-4
#: How far beyond the margin distances are measured: larger allows longer steps in free
#: space, at the cost of more narrow-phase queries per check.
CAP_M = 0.1
#: Advancement steps per edge before it is refused (each step is one check).
MAX_STEPS = 3000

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
                 max_checks: int | None = None, cap_m: float = CAP_M, eps_m: float = EPS_M,
                 max_steps: int = MAX_STEPS) -> CertifiedEdge:
    """Prove the straight segment ``qa -> qb`` keeps ``margin_m`` from every obstacle (and
    the checked self pairs apart) by conservative advancement; ``max_checks`` bounds the
    checks it may spend (then ``reason`` is "budget")."""
    qa, qb = np.asarray(qa, float), np.asarray(qb, float)
    bounds = motion_bounds(checker)
    dq = np.abs(qb - qa)
    link_margin = max(float(margin_m), checker.margin)
    held_margin = max(float(margin_m), checker.held_margin)
    cap = max(link_margin, held_margin) + cap_m
    rates = bounds.radius @ dq
    pair_rates = {pair: float(bounds.pair_radius(*pair) @ dq) for pair in checker.self_pairs}
    held_rates = {}
    if checker.held is not None:
        held_rates = {link: float(bounds.pair_radius(HELD, link) @ dq) for link in checker.links
                      if link not in checker._held_touch and link in bounds.keys}
    result = CertifiedEdge(False, 0)
    if not np.any(dq > 0):
        result.certified = True
        return result
    t = 0.0
    while True:
        if max_checks is not None and result.checks >= max_checks:
            result.reason, result.stuck_at = "budget", qa + t * (qb - qa)
            return result
        if result.checks >= max_steps:
            result.reason, result.stuck_at = "steps", qa + t * (qb - qa)
            return result
        q = qa + t * (qb - qa)
        report = checker.clearance(q, cap)
        result.checks += 1
        result.min_clearance_m = min(result.min_clearance_m, report.minimum)
        step, stuck = np.inf, set()
        for row, key in enumerate(bounds.keys):
            rate = rates[row]
            if rate <= 0:
                continue
            if key is HELD:
                distance, obstacle = report.held if report.held is not None else (cap, None)
                slack = distance - held_margin
            else:
                distance, obstacle = report.links.get(key, (cap, None))
                slack = distance - link_margin
            if slack <= eps_m:
                stuck.add(obstacle)
            step = min(step, slack / rate)
        for pairs, rate_of, body in ((report.pairs, pair_rates, checker.body), (report.held_links, held_rates, checker.body)):
            for pair, rate in rate_of.items():
                if rate <= 0:
                    continue
                slack = pairs.get(pair, cap)
                if slack <= eps_m:
                    stuck.add(body)
                step = min(step, slack / rate)
        if stuck:
            result.reason, result.stuck_at, result.blocking = "clearance", q, frozenset(stuck - {None})
            return result
        t += step
        if t >= 1.0:
            result.certified = True
            return result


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
