"""IK prefers the solution nearest a reference: a grasp from its pregrasp stays on one
branch (no wrist flip), on the real mobile Panda in front of grocery.yaml's display_1."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core.geometry import Pose
from motion import ArmPlanning
from sim import SimWorld, load_scene
from tests.motion.conftest import item_checkers, park_in_front, side_grasp

SHELF = "display_1"
NEAR_RAD = 1.5  # pregrasp -> grasp, max over joints (measured: <= 0.47 rad on every front item)


@pytest.fixture(scope="module")
def world():
    with SimWorld("grocery") as built:
        park_in_front(built, SHELF)
        yield built


def _front_items(scene) -> list[str]:
    items = scene.items_on(SHELF)
    front_x = max(i.placement.offset[0] for i in items)
    return [i.id for i in items if abs(i.placement.offset[0] - front_x) < 1e-9]


FRONT = _front_items(load_scene("grocery"))


def _seeds(world, seed: int, count: int = 20) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    limits = world.robot.arm_limits()
    return [np.asarray(world.robot.ready_configuration, float), *[rng.uniform(*limits) for _ in range(count)]]


def _assert_reaches(ik, q, pose: Pose):
    assert np.linalg.norm(np.subtract(ik.forward(q).position, pose.position)) < 0.005


def _assert_near(q_from, q_to):
    step = np.abs(np.asarray(q_to) - np.asarray(q_from))
    assert step.max() <= NEAR_RAD, step
    assert step[5] <= math.pi and step[6] <= math.pi, f"wrist flip: {step}"


@pytest.mark.parametrize("item_id", FRONT)
def test_grasp_from_its_pregrasp_is_a_short_move_on_one_branch(world, item_id):
    pre_pose, grasp_pose = side_grasp(world, item_id, SHELF)
    ik, full, near = item_checkers(world, item_id)
    pair = ik.solve_approach(pre_pose, grasp_pose, seeds=_seeds(world, 0), second_checker=near)
    assert pair is not None
    np.testing.assert_allclose(world.robot.arm_configuration(), world.robot.ready_configuration, atol=1e-9)
    pre, grasp = pair
    _assert_near(pre, grasp)
    _assert_reaches(ik, pre, pre_pose)
    _assert_reaches(ik, grasp, grasp_pose)
    with full.preserved_state():
        assert not full.colliding_bodies(pre)
        assert not near.colliding_bodies(grasp)
    again = ik.solve_approach(pre_pose, grasp_pose, seeds=_seeds(world, 0), second_checker=near)
    np.testing.assert_array_equal(again[0], pre)
    np.testing.assert_array_equal(again[1], grasp)
    world.robot.set_arm_configuration(world.robot.ready_configuration)  # forward() moved it


@pytest.mark.parametrize("item_id", FRONT)
def test_solve_returns_the_solution_nearest_the_reference_even_after_random_seeds(world, item_id):
    pre_pose, grasp_pose = side_grasp(world, item_id, SHELF)
    ik, full, near = item_checkers(world, item_id)
    pre, _ = ik.solve_approach(pre_pose, grasp_pose, seeds=_seeds(world, 0), second_checker=near)
    ik.checker = near
    # random seeds first: the first valid solution found is far; the reference still wins
    seeds = _seeds(world, 1, count=6)[1:] + [pre]
    grasp = ik.solve(grasp_pose, seeds=seeds, reference=pre, collision_free=True)
    assert grasp is not None
    _assert_near(pre, grasp)
    _assert_reaches(ik, grasp, grasp_pose)
    np.testing.assert_array_equal(ik.solve(grasp_pose, seeds=seeds, reference=pre, collision_free=True), grasp)
    world.robot.set_arm_configuration(world.robot.ready_configuration)


def test_juice_bottle_pregrasp_nearest_ready_has_no_near_grasp_but_the_approach_pair_does(world):
    """The measured case: the pregrasp IK nearest ready sits on joint 6's upper limit, so the
    grasp 10 cm further in is on another branch (3+ rad away); solving the pair avoids it."""
    pre_pose, grasp_pose = side_grasp(world, "juice_bottle_1", SHELF)
    ik, full, near = item_checkers(world, "juice_bottle_1")
    pre = ik.solve(pre_pose, seeds=_seeds(world, 0), collision_free=True)
    ik.checker = near
    grasp = ik.solve(grasp_pose, seeds=[pre, *_seeds(world, 0)[1:]], collision_free=True)
    assert grasp is not None
    far = np.abs(grasp - pre)
    assert far.max() > NEAR_RAD  # no near grasp from that pregrasp
    assert far[6] <= math.pi  # but the nearest found: no flip of the last wrist joint
    ik.checker = full
    pre2, grasp2 = ik.solve_approach(pre_pose, grasp_pose, seeds=_seeds(world, 0), second_checker=near)
    _assert_near(pre2, grasp2)


def test_arm_planning_ik_approach_gives_a_near_pair_and_ik_prefers_its_first_seed(world):
    motion = ArmPlanning(world.robot, world)
    pre_pose, grasp_pose = side_grasp(world, "juice_bottle_1", SHELF)
    full = motion.checker()
    near = motion.checker(exclude=["juice_bottle_1"])
    pre, grasp = motion.ik_approach(pre_pose, grasp_pose, full, near, seed=3)
    assert pre.q is not None and grasp.q is not None
    _assert_near(pre.q, grasp.q)
    again = motion.ik(grasp_pose, near, seeds=[pre.q], seed=3)
    _assert_near(pre.q, again.q)
    np.testing.assert_array_equal(motion.ik(grasp_pose, near, seeds=[pre.q], seed=3).q, again.q)
