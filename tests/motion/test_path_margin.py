"""Free-space arm paths keep a clearance the position-controlled arm can follow without
touching (``ArmPlanning.plan``, ``PATH_MARGIN_M``), relaxed to what the start and goal have;
on the real mobile Panda in front of grocery.yaml's display_1."""

from __future__ import annotations

import math

import numpy as np
import pytest

from motion import ArmPlanning, CollisionChecker, InverseKinematics
from motion.certify import EPS_M
from motion.arm.planning import PATH_MARGIN_M, _obstacle_clearance
from tests.motion.conftest import park_in_front
from sim import SimWorld

SHELF = "display_1"
SEEDS = range(3)
MAX_CHECKS = 4000


def _nearest_along(checker, path, cap, step_rad=0.005) -> float:
    """The independent judge: the smallest obstacle clearance over ``path`` sampled 0.005 rad apart."""
    nearest = cap
    with checker.preserved_state():
        for a, b in zip(path, path[1:]):
            count = max(1, int(math.ceil(np.max(np.abs(b - a)) / step_rad)))
            nearest = min([nearest, *(_obstacle_clearance(checker, a + (b - a) * (k / count), cap)
                                      for k in range(count + 1))])
    return nearest


@pytest.fixture(scope="module")
def front(side_pose):
    """The world, its full checker, ready and the IK solution of coffee_can_1's pregrasp."""
    with SimWorld("grocery") as world:
        robot = world.robot
        park_in_front(world, SHELF)
        ready = np.asarray(robot.ready_configuration, float)
        robot.set_arm_configuration(ready)
        full = CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=world.obstacle_bodies())
        ik = InverseKinematics(world.client, robot.body, robot.arm_joints, robot.ee_link, robot.arm_limits(),
                               ready_q=robot.ready_configuration, checker=full)
        pre_pose = side_pose(world.ground_truth_pose("coffee_can_1").position, 0.10)
        with full.preserved_state():
            rng = np.random.default_rng(0)
            seeds = [ready, *[rng.uniform(*robot.arm_limits()) for _ in range(20)]]
            pregrasp = ik.solve(pre_pose, seeds=seeds, collision_free=True)
        assert pregrasp is not None, "test set-up: no IK for coffee_can_1's pregrasp"
        yield world, full, ready, pregrasp


def _ends_clearance(checker, start, goal, cap) -> float:
    with checker.preserved_state():
        return min(_obstacle_clearance(checker, q, cap) for q in (start, goal))


def test_free_space_paths_keep_the_margin(front):
    world, full, ready, pregrasp = front
    motion = ArmPlanning(world.robot, world)
    ends = _ends_clearance(full, ready, pregrasp, PATH_MARGIN_M)
    keep = min(PATH_MARGIN_M, ends - 2 * EPS_M)
    assert keep > 0.003, f"test set-up: the ends are only {ends} m from obstacles"
    for seed in SEEDS:
        result = motion.plan(ready, pregrasp, full, max_checks=MAX_CHECKS, seed=seed)
        assert result.solved and result.certified, (seed, result.status)
        assert _nearest_along(full, result.path, PATH_MARGIN_M) >= keep - 1e-4, seed


def test_ends_nearer_than_the_margin_relax_it_and_the_query_still_solves(front):
    """A margin larger than the start's clearance (ready's base links stand a centimetre
    above the floor) would make the start invalid: it is relaxed to the ends' clearance."""
    world, full, ready, pregrasp = front
    wide = 0.05
    motion = ArmPlanning(world.robot, world, path_margin_m=wide)
    ends = _ends_clearance(full, ready, pregrasp, wide)
    assert ends < wide, "test set-up: the ends are farther than the wide margin"
    kept = motion._keeping_clearance(full, ready, pregrasp)
    assert kept is not full and kept.margin == pytest.approx(ends - 2 * EPS_M, abs=1e-4)
    result = motion.plan(ready, pregrasp, full, max_checks=MAX_CHECKS, seed=0)
    assert result.solved, result.status
    assert _nearest_along(full, result.path, wide) >= kept.margin - 1e-4


def test_the_margin_checker_counts_on_the_callers_checker_and_zero_keeps_it(front):
    world, full, ready, pregrasp = front
    motion = ArmPlanning(world.robot, world)
    before = full.checks
    result = motion.plan(ready, pregrasp, full, max_checks=MAX_CHECKS, seed=0)
    assert result.solved
    assert full.checks - before >= result.validity_checks > 0  # plus the two clearance checks of the ends
    assert motion._keeping_clearance(full, ready, pregrasp) is motion._keeping_clearance(full, ready, pregrasp)
    assert ArmPlanning(world.robot, world, path_margin_m=0.0)._keeping_clearance(full, ready, pregrasp) is full


def test_a_negative_margin_is_rejected(front):
    world, *_ = front
    with pytest.raises(ValueError, match="path_margin_m"):
        ArmPlanning(world.robot, world, path_margin_m=-0.001)


def test_without_a_path_keeping_the_margin_the_rest_of_the_checks_plan_without_it(front, monkeypatch):
    """The margin's share spent (here: one check), the query is planned again without it."""
    from motion.params import MotionParams

    world, full, ready, pregrasp = front
    motion = ArmPlanning(world.robot, world, params=MotionParams(margin_check_fraction=1e-9))
    result = motion.plan(ready, pregrasp, full, max_checks=MAX_CHECKS, seed=0)
    assert result.solved and result.certified, result.status
    assert 1 < result.validity_checks <= MAX_CHECKS + 1
