"""The path judge: one validator for every returned arm path, from every planner.

The oracle of ``benchmarks/arm_motion.py`` and of the motion tests.

It trusts no certificate and shares no code with the planners (``motion``): each
edge of a path is cut into states no more than ``step_rad`` apart in any joint, and at every
state the whole robot body is tested against each obstacle, and each self-collision pair
against each other, with PyBullet's ``getClosestPoints`` at distance 0 (touching counts as a
collision). An axis-aligned box test skips pairs whose PyBullet bounding boxes (which
contain the shapes) are apart by more than a millimetre; it only saves narrow-phase calls.

The self-collision pairs are the judge's own: pairs of links with collision shapes whose
relative pose some planned joint changes, less those joined directly (parent and child in
the tree once links without shapes are skipped), which touch at their joint by design.
"""

from __future__ import annotations

import contextlib
import itertools
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import pybullet as p

#: The judge's interpolation: no joint moves more than this between two tested states.
STEP_RAD = 0.005
_BOX_SLACK_M = 1e-3


@dataclass(frozen=True)
class Collision:
    """Where a path fails: edge ``edge`` at ``fraction`` of it, against ``other`` (an obstacle
    body id, or the robot's own id with ``links`` for a self collision)."""

    edge: int
    fraction: float
    other: int
    links: tuple[int, int] | None = None


def _apart(a, b) -> bool:
    (a_lo, a_hi), (b_lo, b_hi) = a, b
    return any(a_lo[i] > b_hi[i] + _BOX_SLACK_M or b_lo[i] > a_hi[i] + _BOX_SLACK_M for i in range(3))


def _union(boxes):
    los, his = zip(*boxes)
    return tuple(min(v[i] for v in los) for i in range(3)), tuple(max(v[i] for v in his) for i in range(3))


class PathJudge:
    """Re-checks joint paths of ``joints`` of ``body`` (PyBullet client ``client``) finely."""

    def __init__(self, client: int, body: int, joints: Sequence[int], *, step_rad: float = STEP_RAD):
        self.client, self.body, self.joints = int(client), int(body), [int(j) for j in joints]
        self.step_rad = float(step_rad)
        count = p.getNumJoints(self.body, physicsClientId=self.client)
        self._parent = {j: p.getJointInfo(self.body, j, physicsClientId=self.client)[16] for j in range(count)}
        self.links = [k for k in range(-1, count) if p.getCollisionShapeData(self.body, k, physicsClientId=self.client)]
        self.self_pairs = self._self_pairs()
        self.states_checked = 0

    # ------------------------------------------------------------ the pairs
    def _chain(self, link: int) -> list[int]:
        chain = []
        while link != -1:
            chain.append(link)
            link = self._parent[link]
        return chain

    def _shaped_parent(self, link: int) -> int | None:
        """The nearest ancestor link that has a collision shape (the root is -1)."""
        if link == -1:
            return None
        parent = self._parent[link]
        while parent != -1 and parent not in self.links:
            parent = self._parent[parent]
        return parent if parent in self.links else None

    def _self_pairs(self) -> list[tuple[int, int]]:
        planned = set(self.joints)
        moved_by = {k: frozenset(planned.intersection(self._chain(k))) for k in self.links}
        pairs = []
        for a, b in itertools.combinations(self.links, 2):
            if moved_by[a] == moved_by[b]:
                continue  # rigid relative to each other whatever the planned joints do
            if self._shaped_parent(a) == b or self._shaped_parent(b) == a:
                continue
            pairs.append((a, b))
        return pairs

    # ------------------------------------------------------------ the checks
    @contextlib.contextmanager
    def _kept_state(self):
        saved = [s[0] for s in p.getJointStates(self.body, self.joints, physicsClientId=self.client)]
        try:
            yield
        finally:
            for joint, value in zip(self.joints, saved):
                p.resetJointState(self.body, joint, value, physicsClientId=self.client)

    def _touching(self, body_a: int, body_b: int, **links) -> bool:
        return bool(p.getClosestPoints(body_a, body_b, 0.0, physicsClientId=self.client, **links))

    def collision_at(self, q: Sequence[float], obstacles: Sequence[int]) -> tuple[int, tuple[int, int] | None] | None:
        """(what, self pair or None) the robot at ``q`` touches, or None when it is free."""
        for joint, value in zip(self.joints, q):
            p.resetJointState(self.body, joint, float(value), physicsClientId=self.client)
        self.states_checked += 1
        boxes = {k: p.getAABB(self.body, k, physicsClientId=self.client) for k in self.links}
        robot_box = _union(boxes.values())
        for obstacle in obstacles:
            box = p.getAABB(obstacle, -1, physicsClientId=self.client)
            if p.getNumJoints(obstacle, physicsClientId=self.client):
                box = _union([box] + [p.getAABB(obstacle, k, physicsClientId=self.client)
                                      for k in range(p.getNumJoints(obstacle, physicsClientId=self.client))])
            if not _apart(robot_box, box) and self._touching(self.body, obstacle):
                return obstacle, None
        for a, b in self.self_pairs:
            if not _apart(boxes[a], boxes[b]) and self._touching(self.body, self.body, linkIndexA=a, linkIndexB=b):
                return self.body, (a, b)
        return None

    def first_collision(self, path: Sequence[Sequence[float]], obstacles: Sequence[int]) -> Collision | None:
        """The first state of ``path`` (edges cut at ``step_rad``) that touches something, or None."""
        path = [np.asarray(q, float) for q in path]
        if not path:
            return Collision(0, 0.0, -1)  # an empty path goes nowhere: not a valid answer
        with self._kept_state():
            hit = self.collision_at(path[0], obstacles)
            if hit is not None:
                return Collision(0, 0.0, *hit)
            for edge, (a, b) in enumerate(zip(path, path[1:])):
                pieces = max(1, math.ceil(float(np.max(np.abs(b - a))) / self.step_rad))
                for k in range(1, pieces + 1):
                    hit = self.collision_at(a + (b - a) * (k / pieces), obstacles)
                    if hit is not None:
                        return Collision(edge, k / pieces, *hit)
        return None

    def valid(self, path, obstacles, *, start=None, goal=None) -> bool:
        """``path`` is free at every judged state (and, if given, begins at ``start``, ends at ``goal``)."""
        if start is not None and (not path or not np.allclose(path[0], start, atol=1e-6)):
            return False
        if goal is not None and (not path or not np.allclose(path[-1], goal, atol=1e-6)):
            return False
        return self.first_collision(path, obstacles) is None


def path_length_rad(path) -> float:
    """Joint-space length (sum of the Euclidean norms of the steps) of a path, in radians."""
    states = np.asarray(path, float)
    return float(np.sum(np.linalg.norm(np.diff(states, axis=0), axis=1))) if len(states) > 1 else 0.0
