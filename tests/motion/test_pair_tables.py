"""Self-collision distance tables are built once per state of the joints between their two
links: moving the fingers rebuilds no wrist/elbow table, a finger table serves every opening
in its step with a bound that stays below PyBullet's distance, and another step builds anew."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from motion import CollisionChecker
from motion.spheres import pair_tables
from motion.spheres.checker import SphereChecker
from motion.spheres.pair_tables import PRISMATIC_STEP_M, between
from sim import SimWorld
from tests.motion.conftest import park_in_front


@pytest.fixture(scope="module")
def world():
    with SimWorld("grocery") as world:
        park_in_front(world, "display_1")
        yield world


def _link(world, name: str) -> int:
    robot = world.robot
    for j in range(p.getNumJoints(robot.body, physicsClientId=world.client)):
        if p.getJointInfo(robot.body, j, physicsClientId=world.client)[12].decode() == name:
            return j
    raise AssertionError(f"test set-up: no link {name}")


def _model(world) -> SphereChecker:
    robot = world.robot
    exact = CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=world.obstacle_bodies())
    return SphereChecker(exact)


def _tables(model: SphereChecker, world) -> dict:
    return {(p.getJointInfo(world.robot.body, a, physicsClientId=world.client)[12].decode(),
             p.getJointInfo(world.robot.body, b, physicsClientId=world.client)[12].decode()): t
            for a, b, t in model.tables}


def test_joints_between_two_links_are_those_on_their_kinematic_path(world):
    robot = world.robot
    link5, link7, finger = (_link(world, n) for n in ("panda_link5", "panda_link7", "panda_leftfinger"))
    assert between(world.client, robot.body, link5, link7) == [link5 + 1, link7]  # joints 6 and 7 (0-based 5, 6)
    assert robot.finger_joints[0] in between(world.client, robot.body, link5, finger)
    assert robot.finger_joints[0] not in between(world.client, robot.body, link5, link7)


def test_moving_the_fingers_rebuilds_only_the_finger_tables(world):
    robot = world.robot
    robot.set_gripper(0.08)
    first = _tables(_model(world), world)
    assert ("panda_link5", "panda_link7") in first
    built = set(pair_tables._CACHE)
    robot.set_gripper(0.05)
    second = _tables(_model(world), world)
    for pair, table in second.items():
        if "finger" not in pair[1]:
            assert table is first[pair], f"{pair}: rebuilt although no joint between its links moved"
    new = set(pair_tables._CACHE) - built
    assert new, "another finger opening built no finger table"
    assert all(key[-1] and all(joint in robot.finger_joints for joint, _ in key[-1]) for key in new)
    robot.set_gripper(0.08)


def test_a_finger_table_keeps_its_bound_below_the_distance_within_its_step(world):
    """Built at one opening and read at another of the same step (no rebuild), the bound
    (lowered by the step) is still at most PyBullet's distance, on seeded configurations."""
    robot = world.robot
    lower, upper = robot.arm_limits()
    base = np.floor(0.03 / PRISMATIC_STEP_M) * PRISMATIC_STEP_M  # one finger at the start of a step
    robot.set_gripper(2 * (base + 0.05 * PRISMATIC_STEP_M))
    pair_tables._CACHE.clear()  # built at this opening, not at one an earlier test left
    model = _model(world)
    finger_keys = [key for key in pair_tables._CACHE if key[-1]]
    assert finger_keys, "no table over a pair with a finger between its links"
    robot.set_gripper(2 * (base + 0.95 * PRISMATIC_STEP_M))  # the same step, 0.9 mm further
    built = dict(pair_tables._CACHE)
    _model(world)
    assert pair_tables._CACHE == built, "an opening in the same step built a table again"
    rng = np.random.default_rng(5)
    exact = model.exact
    configurations = rng.uniform(lower, upper, (150, 7))
    with exact.preserved_state():
        for key in finger_keys:
            table, link_a, link_b = pair_tables._CACHE[key], key[1], key[2]
            assert table.slack_m == pytest.approx(PRISMATIC_STEP_M)
            for q in configurations:
                exact.set_configuration(q)
                points = p.getClosestPoints(robot.body, robot.body, pair_tables.CAP_M, linkIndexA=link_a,
                                            linkIndexB=link_b, physicsClientId=world.client)
                distance = min([pt[8] for pt in points] + [pair_tables.CAP_M])
                assert table.lower_bound(q[None, :])[0] <= distance + 1e-9
    robot.set_gripper(0.08)
