"""The benchmark's deep set (a back-row grasp, its front item taken away): goals on one IK
branch nearest ready, and ready -> pregrasp solved inside the default budget (before these, the deep set
validated 0.583). On the real mobile Panda in front of grocery.yaml's display shelf; the
items come from the scene (``back_items``), none is named here."""

from __future__ import annotations

import numpy as np
import pytest

from evaluation.motion.judge import PathJudge
from evaluation.motion.outcomes import query_seed
from evaluation.motion.queries import GoalSolver, Segment, without_bodies, nearest_pair
from evaluation.motion.world import World, back_items, ready_in_front
from motion import DEFAULT_MAX_CHECKS, ArmMotionPlanner, CollisionChecker
from motion.arm.ik import NEAR_RAD

REPS = 3  # the benchmark's seeds (benchmarks/arm_motion.py --reps 3)


@pytest.fixture(scope="module")
def deep():
    """The world and, per back-row item with IK, (name, ready -> pregrasp, pregrasp -> grasp),
    built as ``evaluation.motion.queries.build_queries`` builds them."""
    world = World()
    try:
        ready = ready_in_front(world)
        solver, bodies = GoalSolver(world), world.bodies
        everything = tuple(sorted(bodies.values()))
        queries = []
        for k, (item, occluder) in enumerate(back_items(world.scene)):
            around = without_bodies(everything, bodies[occluder.id])
            near = without_bodies(around, bodies[item.id])
            goal = solver.grasp(item, around, near, 100 + k)  # the benchmark's seed (build_queries, seed 0)
            if goal is not None:
                name = f"{item.id} (behind {occluder.id}, removed)"
                queries.append((name, Segment(ready, goal[0], around), Segment(goal[0], goal[1], near)))
        assert len(queries) >= 3, "test set-up: too few back-row items with IK"
        yield world, ready, queries
    finally:
        world.close()


def test_every_deep_grasp_is_a_short_move_from_its_pregrasp(deep):
    """Before: one back-row grasp was a 7.14 rad wrist flip (4.43 rad on one joint) from its
    pregrasp, inside the shelf, and exhausted the budget on every seed."""
    _, _, queries = deep
    for name, _, approach in queries:
        step = np.abs(approach.goal - approach.start)
        assert step.max() <= NEAR_RAD, (name, step.round(2))


def test_nearest_pair_prefers_a_near_grasp_then_the_pregrasp_nearest_ready():
    ready = np.zeros(7)
    flip = (np.full(7, 0.1), np.full(7, 0.1) + np.eye(7)[6] * 4.0)  # nearest ready, but a wrist flip to its grasp
    near_far = (np.full(7, 2.0), np.full(7, 2.3))
    near_close = (np.full(7, 1.0), np.full(7, 1.4))
    assert nearest_pair([flip, near_far, near_close], ready) is near_close
    assert nearest_pair([flip, near_far], ready) is near_far
    far_flip = (np.full(7, 0.5), np.full(7, 0.5) + np.eye(7)[6] * 3.0)
    assert nearest_pair([flip, far_flip], ready) is far_flip  # no near grasp: the shortest move
    assert nearest_pair([], ready) is None


def test_every_deep_reach_is_solved_certified_and_judged_free_within_the_default_budget(deep):
    """ready -> a back-row pregrasp leaves the shelf cell through a narrow passage: with
    2.25 rad planner steps a third of these ran out of the 4,000 checks (motion.arm.simplify.RANGE_MAX_RAD)."""
    world, _, queries = deep
    robot = world.robot
    judge = PathJudge(robot.client, robot.body, robot.arm_joints)
    failed = []
    for name, reach, approach in queries:
        for rep in range(REPS):
            for segment in (reach, approach):
                checker = CollisionChecker(robot.client, robot.body, robot.arm_joints, obstacles=list(segment.obstacles))
                result = ArmMotionPlanner(checker, seed=query_seed(name, rep)).plan(segment.start, segment.goal)
                assert result.validity_checks <= DEFAULT_MAX_CHECKS + ArmMotionPlanner(checker).simplify_checks
                if not (result.solved and result.certified
                        and judge.valid(result.path, segment.obstacles, start=segment.start, goal=segment.goal)):
                    failed.append((name, rep, result.status.name, result.validity_checks))
                    break
    assert not failed, failed
