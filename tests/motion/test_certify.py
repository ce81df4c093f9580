"""Certified edges: a graze between discrete checks is refused; what is certified survives a 0.005 rad re-check."""

from __future__ import annotations


import numpy as np
import pybullet as p
import pytest

from core.geometry import Pose
from motion import ArmMotionPlanner, CollisionChecker, InverseKinematics, MotionStatus, planner_names
from motion.certify import certify_edge, certify_path, clearance, motion_bounds
from tests.motion.conftest import fine_check, fine_states, park_in_front
from sim import SimWorld


@pytest.fixture(scope="module")
def graze(scene):
    """A sideways swing of the stretched arm whose fingertip grazes a 6 mm cube by 0.5 mm midway.

    The cube is placed deterministically: under the left finger at the middle of the swing,
    lowered until it just touches, then raised 0.5 mm into it.
    """
    qa = np.array(scene.ready_q, float)
    qa[0], qa[1], qa[3] = 1.6, 0.5, -0.9
    qb = qa.copy()
    qb[0] = 2.4
    coarse = list(fine_states([qa, qb], 0.067))
    mid = (coarse[len(coarse) // 2] + coarse[len(coarse) // 2 + 1]) / 2
    scene.checker().set_configuration(mid)
    lo, hi = p.getAABB(scene.robot, 9, physicsClientId=scene.client)
    centre = (np.asarray(lo) + np.asarray(hi)) / 2
    cube = scene.box((5.0, 5.0, 5.0), (0.003, 0.003, 0.003))

    def place(depth):
        position = tuple(centre - np.array([0.0, 0.0, depth]))
        p.resetBasePositionAndOrientation(cube, position, (0, 0, 0, 1), physicsClientId=scene.client)
        return min(pt[8] for pt in p.getClosestPoints(scene.robot, cube, 1.0, linkIndexA=9, physicsClientId=scene.client))

    inside, outside = 0.0, 0.2
    for _ in range(40):
        middle = (inside + outside) / 2
        inside, outside = (middle, outside) if place(middle) < 0 else (inside, middle)
    place(inside - 0.0005)
    p.resetJointStatesMultiDof(scene.robot, scene.joints, [[v] for v in scene.ready_q], physicsClientId=scene.client)
    yield qa, qb, scene.checker(obstacles=[*scene.obstacles, cube]), cube
    p.removeBody(cube, physicsClientId=scene.client)


def test_motion_bounds_grow_towards_the_shoulder_and_vanish_for_distal_joints(scene):
    bounds = motion_bounds(scene.checker())
    hand = bounds.row(8)
    assert np.all(np.diff(bounds.radius[hand]) <= 1e-12) and bounds.radius[hand, 0] > 0.8
    assert np.all(bounds.radius[bounds.row(1), 2:] == 0) and bounds.radius[bounds.row(1), 1] > 0  # joints 0, 1 move link 1
    assert motion_bounds(scene.checker()) is not bounds  # once per checker
    checker = scene.checker()
    assert motion_bounds(checker) is motion_bounds(checker)


def test_motion_bounds_do_not_depend_on_where_the_robot_is_when_they_are_measured(scene):
    first = scene.checker()
    first.set_configuration(scene.ready_q)
    at_ready = motion_bounds(first).radius
    elsewhere = scene.checker()
    turned = np.array(scene.ready_q, dtype=float)
    turned[0] += 0.9  # the arm turned about its first joint: its links' world AABBs change size
    with elsewhere.preserved_state():
        elsewhere.set_configuration(turned)
        assert np.array_equal(motion_bounds(elsewhere).radius, at_ready)
        assert np.allclose(elsewhere.configuration(), turned)  # measuring leaves the robot where it was


def test_clearance_is_a_counted_check_and_agrees_with_validity(scene):
    checker = scene.checker()
    before = checker.checks
    with checker.preserved_state():
        free = clearance(checker, scene.ready_q, 0.1)
        inside = scene.ik().solve(Pose((0.55, 0.25, 0.3), scene.down))
        hit = clearance(checker, inside, 0.1)
    assert checker.checks - before == 2
    assert 0 < free <= 0.1 and hit < 0


def test_a_graze_between_discrete_checks_is_refused(graze):
    qa, qb, checker, cube = graze
    with checker.preserved_state():
        assert checker.is_valid(qa) and checker.is_valid(qb)
    hits = fine_check(checker, [qa, qb])
    assert hits and len(hits) < 20  # a graze: a few of the 161 fine states
    edge = certify_edge(checker, qa, qb)
    assert not edge.certified and edge.reason == "clearance" and cube in edge.blocking
    assert edge.checks > 0 and edge.stuck_at is not None and edge.min_clearance_m < 1e-3
    assert not certify_path(checker, [qa, (qa + qb) / 2, qb]).certified


def test_the_planner_never_returns_the_grazing_segment(graze):
    qa, qb, checker, _ = graze
    result = ArmMotionPlanner(checker, seed=0).plan(qa, qb)
    assert result.solved and result.certified, result.status
    assert len(result.path) > 2 and not fine_check(checker, result.path)


def test_certified_random_edges_near_the_shelf_survive_the_fine_check(scene):
    checker = scene.checker()
    rng = np.random.default_rng(7)
    ik = scene.ik(checker)
    anchors = [ik.solve(Pose(position, scene.down), collision_free=True)
               for position in ((0.5, 0.25, 0.4), (0.5, -0.25, 0.4), (0.65, 0.2, 0.36))]
    edges, certified = 0, 0
    while edges < 200:
        qa = anchors[edges % len(anchors)] + rng.normal(0.0, 0.15, 7)
        qb = qa + rng.normal(0.0, 0.2, 7)
        with checker.preserved_state():
            if not (checker.is_valid(qa) and checker.is_valid(qb)):
                continue
        edges += 1
        if certify_edge(checker, qa, qb).certified:
            certified += 1
            assert not fine_check(checker, [qa, qb]), (qa, qb)
    assert certified >= 50  # the proof is not vacuous


def test_a_margin_is_kept_everywhere_on_a_certified_edge(scene):
    checker = scene.checker()
    qa = scene.ready_q
    qb = scene.ready_q + np.array([0.4, 0.2, 0.0, 0.2, 0.0, -0.2, 0.3])
    assert certify_edge(checker, qa, qb, margin_m=0.01).certified
    with checker.preserved_state():
        # the margin is kept from obstacles (self pairs need only no penetration)
        nearest = min(min([0.2, *(d for d, _ in checker.clearance(q, 0.2).links.values())])
                      for q in fine_states([qa, qb], 0.01))
    assert 0.01 <= nearest < 0.19
    assert not certify_edge(checker, qa, qb, margin_m=nearest + 0.005).certified


def test_certification_is_counted_and_reproducible(graze):
    qa, qb, checker, _ = graze
    runs = []
    for _ in range(2):
        before = checker.checks
        result = ArmMotionPlanner(checker, seed=4, max_checks=6000).plan(qa, qb)
        assert result.validity_checks == checker.checks - before
        runs.append(result)
    assert runs[0].solved and runs[0].validity_checks == runs[1].validity_checks
    assert np.array_equal(np.array(runs[0].path), np.array(runs[1].path))
    tight = ArmMotionPlanner(checker, seed=4, max_checks=60).plan(qa, qb)
    assert tight.status is MotionStatus.BUDGET_EXHAUSTED and not tight.certified and not tight.path


# ---------------------------------------------------------------- grocery queries
@pytest.fixture(scope="module")
def grocery(side_pose):
    """Front-item pregrasp -> grasp (coffee_can_1) and ready -> a back-row pregrasp (level 1,
    the free back slot at y 0.36: the hand reaches between the front row's neighbours)."""
    with SimWorld("grocery") as world:
        robot = world.robot
        park_in_front(world, "display_1")
        obstacles = world.obstacle_bodies()
        target = world.body_of("coffee_can_1")
        full = CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=obstacles)
        near = CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=[b for b in obstacles if b != target])
        rng = np.random.default_rng(0)

        def solve(checker, pose, seeds):
            ik = InverseKinematics(world.client, robot.body, robot.arm_joints, robot.ee_link, robot.arm_limits(),
                                   ready_q=robot.ready_configuration, checker=checker)
            with checker.preserved_state():
                q = ik.solve(pose, seeds=[*seeds, *[rng.uniform(*robot.arm_limits()) for _ in range(20)]],
                             collision_free=True)
            assert q is not None, f"test set-up: no IK for {pose}"
            return q

        ready = np.asarray(robot.ready_configuration, float)
        can = np.asarray(world.ground_truth_pose("coffee_can_1").position)
        pre = solve(full, side_pose(can, 0.10), [ready])
        grasp = solve(near, side_pose(can, 0.0), [pre])
        back_slot = can + np.array([-0.18, 0.36, 0.0])
        deep = solve(full, side_pose(back_slot, 0.10), [ready])
        yield [("front pregrasp -> grasp", near, pre, grasp), ("ready -> back-row pregrasp", full, ready, deep)]


@pytest.mark.parametrize("name", planner_names())
def test_every_planner_returns_only_paths_that_pass_the_fine_check(grocery, name):
    for label, checker, start, goal in grocery:
        result = ArmMotionPlanner(checker, planner=name, seed=1, max_checks=12000).plan(start, goal)
        if name == "RRTConnect":
            assert result.solved, f"{label}: {result.status}"
        if result.solved:
            assert result.certified
            assert not fine_check(checker, result.path), f"{name}, {label}: a certified path collides"
        else:
            assert not result.path and not result.certified
