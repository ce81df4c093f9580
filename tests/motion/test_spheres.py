"""The sphere collision model: conservative against PyBullet, stored data covering the meshes,
numpy kinematics equal to PyBullet's, and planning with it returns only certified paths."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pybullet as p
import pytest
from scipy.spatial import ConvexHull

from core.errors import DomainError
from core.geometry import Pose
from motion import ArmMotionPlanner, CollisionChecker, InverseKinematics
from motion.kinematics import JointChain
from motion.spheres.primitives import body_primitives, signed_distance
from motion.spheres.checker import SphereChecker, box_cells
from motion.spheres.build import link_name, link_shapes, spheres_for
from tests.motion.conftest import park_in_front
from sim import SimWorld

SAMPLES = 10_000


@pytest.fixture(scope="module")
def grocery():
    """The mobile Panda parked 0.5 m in front of grocery.yaml's display, as test_certify places it."""
    with SimWorld("grocery") as world:
        park_in_front(world, "display_1")
        yield world


@pytest.fixture(scope="module")
def checkers(grocery):
    robot = grocery.robot
    exact = CollisionChecker(grocery.client, robot.body, robot.arm_joints, obstacles=grocery.obstacle_bodies())
    return exact, SphereChecker(exact)


@pytest.fixture(scope="module")
def samples(grocery, checkers, side_pose):
    """10,000 seeded configurations: half uniform in the joint limits, half around side
    pregrasps and grasps of the display's items (the arm among the shelf boards and items)."""
    exact, _ = checkers
    robot = grocery.robot
    lower, upper = robot.arm_limits()
    rng = np.random.default_rng(13)
    ik = InverseKinematics(grocery.client, robot.body, robot.arm_joints, robot.ee_link, (lower, upper),
                           ready_q=robot.ready_configuration)
    anchors = []
    with exact.preserved_state():
        for item in ("coffee_can_1", "soup_can_1", "cereal_box_1", "juice_bottle_1"):
            centre = grocery.ground_truth_pose(item).position
            for back in (0.0, 0.1):
                seeds = [robot.ready_configuration, *rng.uniform(lower, upper, (6, 7))]
                q = ik.solve(side_pose(centre, back), seeds=seeds)
                if q is not None:
                    anchors.append(q)
    assert len(anchors) >= 4, "test set-up: too few IK anchors near the shelf"
    uniform = rng.uniform(lower, upper, (SAMPLES // 2, 7))
    near = np.asarray(anchors)[rng.integers(len(anchors), size=SAMPLES - len(uniform))]
    near = np.clip(near + rng.normal(0.0, 0.25, near.shape), lower, upper)
    return np.vstack([uniform, near])


def test_the_sphere_model_is_conservative_on_10000_samples_near_the_shelf(checkers, samples):
    exact, spheres = checkers
    alarm = spheres.spheres_collide(samples)  # vectorised over all samples
    with exact.preserved_state():
        collides = np.array([not exact.is_valid(q) for q in samples])
    assert 0.2 < collides.mean() < 0.9  # the samples are neither all free nor all blocked
    missed = np.flatnonzero(collides & ~alarm)
    assert not len(missed), f"{len(missed)} colliding configurations the spheres call free, e.g. {samples[missed[0]]}"
    free = ~collides
    # the hulls behind the spheres settle most alarms: few free configurations are left to PyBullet
    assert (alarm & free).sum() < 0.15 * free.sum(), f"false alarms on {(alarm & free).mean():.1%} of the samples"


def test_the_first_alarm_test_agrees_with_the_full_test(checkers, samples):
    _, spheres = checkers
    for q in samples[::50]:
        full = spheres.alarm_count(q)
        first = spheres.alarm_count(q, first_only=True)
        assert (first > 0) == (full > 0) and first <= 1


def test_compiled_code_is_not_cached_inside_the_package():
    from motion.spheres import kernel as sphere_kernel, numba_cache

    package = Path(sphere_kernel.__file__).resolve().parent
    if numba_cache.CACHE_DIRECTORY is not None:  # None: no writable place, compiled per process
        assert package not in Path(numba_cache.CACHE_DIRECTORY).resolve().parents


def test_is_valid_gives_the_exact_answers_and_counts_its_work(checkers, samples):
    exact, spheres = checkers
    subset = samples[::20]
    with exact.preserved_state():
        expected = [exact.is_valid(q) for q in subset]
        before, fallbacks = exact.checks, spheres.fallbacks
        answers = [spheres.is_valid(q) for q in subset]
    assert answers == expected
    assert exact.checks - before == len(subset)  # one check per configuration, whoever answers it
    assert spheres.fallbacks > fallbacks  # some were asked of PyBullet


def test_stored_spheres_cover_every_vertex_and_the_surface_of_each_link(grocery):
    client, body = grocery.client, grocery.robot.body
    data = spheres_for(client, body)
    rng = np.random.default_rng(3)
    covered = 0
    for link in range(-1, p.getNumJoints(body, physicsClientId=client)):
        shapes = link_shapes(client, body, link)
        if not shapes:
            continue
        spheres = np.asarray(data["links"][link_name(client, body, link)]["spheres"])
        for points in shapes:
            facets = points[ConvexHull(points).simplices]  # the surface PyBullet collides with
            weights = rng.dirichlet(np.ones(3), 3000)
            surface = np.einsum("nk,nkj->nj", weights, facets[rng.integers(len(facets), size=3000)])
            for probe in (points, surface):
                gap = np.linalg.norm(probe[:, None, :] - spheres[None, :, :3], axis=2) - spheres[None, :, 3]
                assert np.all(gap.min(axis=1) <= 1e-9), f"link {link}: a point {gap.min(axis=1).max():.4f} m outside"
        covered += 1
    assert covered >= 10  # base, panda_link0..7, hand, fingers


def test_numpy_kinematics_match_pybullet_link_frames(grocery, checkers):
    exact, _ = checkers
    robot = grocery.robot
    chain = JointChain(grocery.client, robot.body, robot.arm_joints)
    links = list(range(p.getNumJoints(robot.body, physicsClientId=grocery.client)))
    rng = np.random.default_rng(5)
    configurations = rng.uniform(*robot.arm_limits(), (30, 7))
    poses = chain.link_poses(configurations, links)
    with exact.preserved_state():
        for q, expected in zip(configurations, poses):
            exact.set_configuration(q)
            for link, pose in zip(links, expected):
                state = p.getLinkState(robot.body, link, computeForwardKinematics=True, physicsClientId=grocery.client)
                truth = Pose(tuple(state[4]), tuple(state[5])).matrix()
                assert np.abs(pose[:3, 3] - truth[:3, 3]).max() < 1e-6
                assert np.abs(pose[:3, :3] - truth[:3, :3]).max() < 5e-6  # PyBullet returns float quaternions


def test_primitives_and_distances_agree_with_pybullet(grocery):
    display = grocery.body_of("display_1")
    prims = body_primitives(grocery.client, display)
    assert len(prims) >= 5 and not prims.cylinder.any()
    can = body_primitives(grocery.client, grocery.body_of("coffee_can_1"))
    assert can.cylinder.all()
    centre = can.centre[0]
    probes = centre + np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [0.0, 0.0, 0.5]])
    d = signed_distance(probes, can.rotation[0], can.centre[0], can.half[0], can.cylinder[0])
    radius, half_height = can.half[0][0], can.half[0][2]
    assert np.allclose(d, [-min(radius, half_height), 0.2 - radius, 0.5 - half_height])
    cells = box_cells(np.array([0.1, 0.02, 0.05]))
    corners = np.array([[x, y, z] for x in (-0.1, 0.1) for y in (-0.02, 0.02) for z in (-0.05, 0.05)])
    assert np.all((np.linalg.norm(corners[:, None] - cells[None, :, :3], axis=2) <= cells[None, :, 3] + 1e-12).any(1))


def test_held_object_spheres_follow_the_hand(grocery):
    from motion import HeldObject

    robot = grocery.robot
    item = grocery.body_of("soup_can_1")
    link_from_object = Pose((0.0, 0.0, 0.1), (0.0, 0.0, 0.0, 1.0))
    held = HeldObject(item, robot.hand_link, link_from_object)
    obstacles = [b for b in grocery.obstacle_bodies() if b != item]
    exact = CollisionChecker(grocery.client, robot.body, robot.arm_joints, obstacles=obstacles, held=held)
    spheres = SphereChecker(exact)
    rng = np.random.default_rng(11)
    samples = rng.uniform(*robot.arm_limits(), (600, 7))
    alarm = spheres.spheres_collide(samples)
    with exact.preserved_state():
        collides = np.array([not exact.is_valid(q) for q in samples])
    assert not np.any(collides & ~alarm)


def test_planning_with_spheres_returns_certified_paths_that_pass_the_fine_check(grocery, checkers, side_pose):
    robot = grocery.robot
    exact, _ = checkers
    target = grocery.body_of("coffee_can_1")
    near = CollisionChecker(grocery.client, robot.body, robot.arm_joints,
                            obstacles=[b for b in grocery.obstacle_bodies() if b != target])
    ik = InverseKinematics(grocery.client, robot.body, robot.arm_joints, robot.ee_link, robot.arm_limits(),
                           ready_q=robot.ready_configuration, checker=exact)
    rng = np.random.default_rng(0)
    can = np.asarray(grocery.ground_truth_pose("coffee_can_1").position)
    ready = np.asarray(robot.ready_configuration, float)
    with exact.preserved_state():
        seeds = [ready, *[rng.uniform(*robot.arm_limits()) for _ in range(20)]]
        pre = ik.solve(side_pose(can, 0.10), seeds=seeds, collision_free=True)
        assert pre is not None, "test set-up: no IK for the pregrasp"
        grasp = InverseKinematics(grocery.client, robot.body, robot.arm_joints, robot.ee_link, robot.arm_limits(),
                                  ready_q=pre, checker=near).solve(side_pose(can, 0.0), seeds=[pre], collision_free=True)
        assert grasp is not None, "test set-up: no IK for the grasp"
    for checker, start, goal in ((exact, ready, pre), (near, pre, grasp)):
        runs = {model: ArmMotionPlanner(checker, seed=2, max_checks=12000, collision_model=model).plan(start, goal)
                for model in ("spheres", "exact")}
        result = runs["spheres"]
        assert result.solved and result.certified, result.status
        with checker.preserved_state():
            for a, b in zip(result.path, result.path[1:]):
                count = max(1, int(math.ceil(np.max(np.abs(b - a)) / 0.005)))
                assert all(checker.is_valid(a + (b - a) * (k / count)) for k in range(count + 1))
        # the same validity answers in the same order: the same seeded path (the check counts
        # differ by certification: with spheres it advances on their bounds, in other steps)
        assert np.array_equal(np.array(result.path), np.array(runs["exact"].path))
        assert runs["exact"].certified


def test_an_unknown_collision_model_is_a_named_error(checkers):
    exact, _ = checkers
    with pytest.raises(DomainError, match="collision_model"):
        ArmMotionPlanner(exact, collision_model="capsules")


def test_configurations_outside_the_joint_limits_get_the_exact_answers(grocery, checkers):
    """The distance tables (and the pairs they prove apart) hold only within the joint limits:
    outside them the sphere model raises an alarm and asks PyBullet."""
    exact, spheres = checkers
    lower, upper = grocery.robot.arm_limits()
    rng = np.random.default_rng(17)
    configurations = rng.uniform(np.asarray(lower) - 1.0, np.asarray(upper) + 1.0, (200, 7))
    outside = np.any((configurations < lower) | (configurations > upper), axis=1)
    assert outside.sum() > 50
    assert spheres.spheres_collide(configurations[outside]).all()
    with exact.preserved_state():
        assert [spheres.is_valid(q) for q in configurations] == [exact.is_valid(q) for q in configurations]


def test_a_walk_of_states_stops_where_the_budget_does(checkers, samples):
    """``states_valid`` walks the states the spheres clear in one call: a state past the
    budget is refused (False) even when every state before it is clear, and the walk
    spends exactly the checks the budget allows."""
    from motion.budget import CheckBudget

    exact, spheres = checkers
    clear = np.array([q for q in samples[:2000] if spheres.alarm_count(q, first_only=True) == 0][:5])
    assert len(clear) == 5, "test set-up: too few configurations the spheres clear"
    with exact.preserved_state():
        for max_checks, expected in ((4, False), (5, True), (1, False)):
            budget = CheckBudget(lambda: exact.checks, max_checks=max_checks, safety_time_s=30.0)
            assert spheres.states_valid(clear, budget) is expected, max_checks
            assert budget.used == min(max_checks, len(clear))
        assert spheres.states_valid(clear) is True
