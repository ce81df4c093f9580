"""What a failed motion sweeps through (``ArmPlanning.line_hits``, ``joint_line_hits``,
``path_blockers``): the blame of a motion comes from every state of it, not its goal only.

A fixed Panda, a bench, a can on it and a slim box beside the straight hand line to the
can: the hand (wider than the can) passes through the box on the way in; the pregrasp
is clear of it, and so is the grasp on some IK branch."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core.geometry import Pose, quaternion_from_rotation
from motion import ArmPlanning, MotionStatus
from sim import SimWorld
from sim.scene import scene_from_dict

TOP_M = 0.72
SCENE = {
    "name": "path_hits", "robot": {"model": "fixed_panda", "id": "robot_1", "base": {"x": 0.0, "y": 0.0, "yaw": 0.0}},
    "furniture": [{"id": "bench_a", "cls": "Table", "pose": {"x": 0.70, "y": 0.0, "yaw": math.pi},
                   "size": [0.8, 1.2, TOP_M], "levels": [TOP_M], "board": 0.03}],
    "items": [{"id": "soda_can_7", "cls": "SodaCan", "shape": "cylinder", "size": [0.066, 0.066, 0.20], "mass": 0.3,
               "pose": {"x": 0.70, "y": 0.0, "z": TOP_M + 0.10, "yaw": 0.0}},
              {"id": "tea_box_7", "cls": "TeaBox", "shape": "box", "size": [0.04, 0.04, 0.12], "mass": 0.3,
               "pose": {"x": 0.50, "y": 0.085, "z": TOP_M + 0.06, "yaw": 0.0}}],
}
#: a level hand pointing +x (its z axis), the fingers closing along y
HAND = quaternion_from_rotation(np.column_stack([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]))


@pytest.fixture(scope="module")
def world():
    world = SimWorld(scene_from_dict(SCENE, source="test"), seed=0)
    yield world
    world.close()


def _line(world):
    motion = ArmPlanning(world.robot, world)
    checker = motion.checker(exclude=["soda_can_7"])
    pregrasp, grasp = Pose((0.42, 0.0, 0.82), HAND), Pose((0.72, 0.0, 0.82), HAND)
    start = motion.ik(pregrasp, checker, seed=0)
    end = motion.ik(grasp, checker, seeds=[start.q], seed=0)
    assert start.q is not None and end.q is not None   # both ends are free
    return motion, checker, start.q, end.q, grasp


def test_the_hand_line_is_swept_whole_and_names_what_it_passes(world):
    motion, checker, start, _, grasp = _line(world)
    box = world.body_of("tea_box_7")
    result = motion.cartesian(start, grasp, checker)
    assert result.status is MotionStatus.PATH_IN_COLLISION and result.colliding_at_goal == {box}
    before = checker.checks
    hits = motion.line_hits(start, grasp, checker)
    assert checker.checks - before == len(hits) >= 25        # one check per waypoint, all of the 0.30 m
    colliding = [k for k, bodies in enumerate(hits) if bodies]
    assert colliding and all(hits[k] == {box} for k in colliding)
    assert 0 < colliding[0] and len(colliding) > 1             # first met midway, and swept on (cartesian stops)
    movable = {"tea_box_7", "soda_can_7"}.__contains__
    assert motion.path_blockers(hits, movable, every=True) == ("tea_box_7",)


def test_the_joint_line_between_the_ends_names_the_box_in_the_way(world):
    motion, checker, start, goal, _ = _line(world)
    hits = motion.joint_line_hits(start, goal, checker, step_rad=0.02)
    box = world.body_of("tea_box_7")
    assert any(bodies == {box} for bodies in hits)
    assert motion.path_blockers(hits, {"tea_box_7"}.__contains__) == ("tea_box_7",)
    # the bench is not movable: a state that also touches it would name nothing
    bench = world.body_of("bench_a")
    assert motion.path_blockers([{box, bench}], {"tea_box_7"}.__contains__) == ()
