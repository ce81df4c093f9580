"""The arm-motion query sets: front, deep and cross, on the scene's display shelf.

A query is a short sequence of straight-to-plan segments (start, goal, obstacle bodies);
it succeeds when every segment does. Goals come from IK of side grasps at the items' true
poses, solved once (seeded) before any planner runs, so every planner, ours and the peer,
gets the same start and goal configurations: a pregrasp and grasp on one IK branch (no
wrist flip between them, as the robot's ``ArmPlanning.ik_approach`` asks), and of such
pairs the one with the pregrasp nearest ready (``nearest_pair``).

- front: ready -> pregrasp -> grasp of each front-row item. While the gripper closes in
  (pregrasp -> grasp) the target is not an obstacle (MoveIt's pick pipeline allows the same).
- deep: the same for each back-row item (one behind a front item on the same board), with
  that front item taken out of the world, as after the robot relocated it.
- cross: pregrasp -> pregrasp of two front items on different boards (seeded pairs).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from evaluation.motion.world import back_items, front_items, side_grasp
from motion import CollisionChecker, InverseKinematics
from motion.arm.ik import NEAR_RAD

QUERY_SETS = ("front", "deep", "cross")
#: Random IK seeds per round (besides the current and ready configurations). 60, not 20: a
#: branch with a near grasp and a pregrasp reachable from ready can be rare (1 seed in 50
#: for one back-row item), and 20 seeds missed it.
IK_RANDOM_SEEDS = 60
IK_ATTEMPTS = 3  # seeded IK rounds per item before it counts as without IK


@dataclass(frozen=True)
class Segment:
    """One planner call: from ``start`` to ``goal`` among ``obstacles`` (PyBullet body ids)."""

    start: np.ndarray
    goal: np.ndarray
    obstacles: tuple[int, ...]


@dataclass(frozen=True)
class Query:
    """A named motion of a query set: its segments are planned one after the other."""

    name: str
    kind: str
    segments: tuple[Segment, ...]


class GoalSolver:
    """Collision-free IK of side grasps, one seeded generator per item (reproducible, order-free)."""

    def __init__(self, world):
        self.world = world
        self.robot = world.robot
        self.limits = self.robot.arm_limits()
        self._checkers: dict[tuple[int, ...], CollisionChecker] = {}

    def checker(self, obstacles: tuple[int, ...]) -> CollisionChecker:
        if obstacles not in self._checkers:
            robot = self.robot
            self._checkers[obstacles] = CollisionChecker(robot.client, robot.body, robot.arm_joints,
                                                         obstacles=list(obstacles))
        return self._checkers[obstacles]

    def _ik(self, checker: CollisionChecker, ready_q) -> InverseKinematics:
        robot = self.robot
        return InverseKinematics(robot.client, robot.body, robot.arm_joints, robot.ee_link, self.limits,
                                 ready_q=ready_q, checker=checker)

    def grasp(self, item, around: tuple[int, ...], near: tuple[int, ...], seed: int):
        """(pregrasp_q, grasp_q) of ``item``, free among ``around`` and ``near`` resp., or None
        (after ``IK_ATTEMPTS`` rounds of seeded random restarts)."""
        for attempt in range(IK_ATTEMPTS):
            goal = self._grasp_once(item, around, near, np.random.default_rng([seed, attempt]))
            if goal is not None:
                return goal
        return None

    def _grasp_once(self, item, around, near, rng):
        """One seeded round: of the (pregrasp, grasp) pairs on one IK branch (the grasp a short
        move from its pregrasp, ``InverseKinematics.solve_approach`` from each seed), the one
        whose pregrasp is nearest ready (``nearest_pair``)."""
        pre_pose, grasp_pose = side_grasp(self.world.scene, item, self.world.true_pose(item.id))
        ik = self._ik(self.checker(around), self.robot.ready_configuration)
        pairs = [ik.solve_approach(pre_pose, grasp_pose, seeds=[seed], second_checker=self.checker(near))
                 for seed in ik.seeds(rng, IK_RANDOM_SEEDS)]
        pair = nearest_pair([pair for pair in pairs if pair is not None], ik.ready_q)
        return None if pair is None else (np.asarray(pair[0], float), np.asarray(pair[1], float))


def nearest_pair(pairs, ready, near_rad: float = NEAR_RAD):
    """The (pregrasp, grasp) pair to plan for, or None without pairs: of the pairs whose grasp
    is within ``near_rad`` of its pregrasp on every joint (no wrist flip), the one with the
    pregrasp nearest ``ready`` (joint-space distance); without such pairs the one with the
    shortest pregrasp -> grasp move.

    Why not the first pair found: the pregrasp nearest ready can have its grasp only a wrist
    flip away (a 7 rad move inside the shelf), and of the branches with a near grasp the first
    found can sit a whole shoulder flip farther from ready than another, behind the board edge
    the other reaches in a straight line (measured on the deep set: 5.86 rad against 4.89).
    """
    ready = np.asarray(ready, float)
    near = [pair for pair in pairs if np.max(np.abs(pair[1] - pair[0])) <= near_rad]
    if near:
        return min(near, key=lambda pair: float(np.linalg.norm(pair[0] - ready)))
    return min(pairs, key=lambda pair: float(np.max(np.abs(pair[1] - pair[0]))), default=None)


def without_bodies(obstacles: tuple[int, ...], *bodies: int) -> tuple[int, ...]:
    return tuple(b for b in obstacles if b not in bodies)


def _pick(name: str, kind: str, ready, pre, grasp, around, near) -> Query:
    return Query(name, kind, (Segment(ready, pre, around), Segment(pre, grasp, near)))


def build_queries(world, ready, *, cross_count: int, seed: int = 0):
    """({set name: [Query]}, {set name: [items without collision-free IK]})."""
    solver = GoalSolver(world)
    bodies = world.bodies
    everything = tuple(sorted(bodies.values()))
    queries = {kind: [] for kind in QUERY_SETS}
    missing = {kind: [] for kind in QUERY_SETS}
    pregrasps = {}
    for k, item in enumerate(front_items(world.scene)):
        near = without_bodies(everything, bodies[item.id])
        goal = solver.grasp(item, everything, near, seed + k)
        if goal is None:
            missing["front"].append(item.id)
            continue
        pregrasps[item.id] = (item.placement.level, goal[0])
        queries["front"].append(_pick(item.id, "front", ready, *goal, everything, near))
    for k, (item, occluder) in enumerate(back_items(world.scene)):
        around = without_bodies(everything, bodies[occluder.id])
        near = without_bodies(around, bodies[item.id])
        goal = solver.grasp(item, around, near, seed + 100 + k)
        if goal is None:
            missing["deep"].append(item.id)
            continue
        queries["deep"].append(_pick(f"{item.id} (behind {occluder.id}, removed)", "deep", ready, *goal, around, near))
    queries["cross"] = cross_queries(pregrasps, everything, cross_count, seed)
    if len(queries["cross"]) < cross_count:
        missing["cross"].append(f"{cross_count - len(queries['cross'])} pairs (too few boards with IK goals)")
    return queries, missing


def cross_queries(pregrasps: dict, obstacles: tuple[int, ...], count: int, seed: int) -> list[Query]:
    """``count`` seeded ordered pairs of front pregrasps on different boards: pregrasp -> pregrasp."""
    pairs = [(a, b) for a, b in itertools.permutations(sorted(pregrasps), 2) if pregrasps[a][0] != pregrasps[b][0]]
    rng = np.random.default_rng(seed)
    chosen = [pairs[i] for i in sorted(rng.choice(len(pairs), size=min(count, len(pairs)), replace=False))] if pairs else []
    return [Query(f"{a} -> {b}", "cross", (Segment(pregrasps[a][1], pregrasps[b][1], obstacles),))
            for a, b in chosen]
