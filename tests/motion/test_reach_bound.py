"""Failing fast on reach: the arm's reach bound holds over sampled configurations, and a pose
beyond it is answered without IK (no solver run, no check), while one within is still solved."""

from __future__ import annotations

import numpy as np
import pytest

from core.geometry import Pose
from motion.arm import ik as ik_module
from motion.arm.planning import ArmPlanning
from sim import SimWorld


@pytest.fixture(scope="module")
def world():
    with SimWorld("grocery") as world:
        yield world


def test_the_reach_bound_is_an_upper_bound_of_the_hand_distance(world):
    motion = ArmPlanning(world.robot, world)
    bound = motion.reach_bound()
    saved = world.robot.arm_configuration()
    rng = np.random.default_rng(3)
    farthest = 0.0
    for q in rng.uniform(*motion.limits, (1500, 7)):
        world.robot.set_arm_configuration(q)
        farthest = max(farthest, motion.reach_to(world.robot.ee_pose().position))
    world.robot.set_arm_configuration(saved)
    assert farthest <= bound
    assert bound < 2 * farthest  # a bound, not infinity


def test_a_pose_beyond_the_bound_is_answered_without_ik(world, monkeypatch):
    motion = ArmPlanning(world.robot, world)
    checker = motion.checker()
    shoulder = motion.shoulder()
    hand = world.robot.ee_pose()
    direction = np.asarray(hand.position) - shoulder
    direction /= np.linalg.norm(direction)
    far = Pose(tuple(shoulder + direction * (motion.reach_bound() + 0.02)), hand.orientation)
    calls = []
    real_solve = ik_module.InverseKinematics.solve
    monkeypatch.setattr(ik_module.InverseKinematics, "solve",
                        lambda self, *a, **k: calls.append(1) or real_solve(self, *a, **k))
    before = checker.checks
    answer = motion.ik(far, checker, seed=1)
    assert answer.q is None and answer.beyond_reach and answer.reachable == 0
    assert calls == [] and checker.checks == before
    pre, grasp = motion.ik_approach(far, far, checker, checker, seed=1)
    assert pre.beyond_reach and grasp.beyond_reach and calls == []
    near = motion.ik(hand, checker, seeds=[world.robot.arm_configuration()], seed=1)  # where the hand is now
    assert near.q is not None and not near.beyond_reach and calls == [1]
