"""Certification on sphere and hull lower bounds: never above PyBullet's distances, the same
refusals, paths that pass the fine check, and far fewer whole-robot clearance queries."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from core.geometry import Pose
from motion import CollisionChecker, HeldObject, InverseKinematics
from motion.certify import certify_edge
from motion.spheres.bounds import sphere_bounds
from motion.spheres.checker import SphereChecker
from tests.motion.conftest import fine_check, park_in_front
from tests.motion.test_certify import graze  # noqa: F401  (a fixture)
from sim import SimWorld

CAP_M = 0.3


class CountingChecker(CollisionChecker):
    """A real checker that counts its whole-robot clearance queries."""

    clearance_queries = 0

    def clearance(self, q, cap):
        self.clearance_queries += 1
        return super().clearance(q, cap)


@pytest.fixture(scope="module")
def grocery():
    with SimWorld("grocery") as world:
        park_in_front(world, "display_1")
        yield world


def _measured(checker: CollisionChecker, kind: str, key) -> float:
    """PyBullet's distance of one target of a bounds report (the robot where the checker put it)."""
    client, body = checker.client, checker.body
    if kind == "pairs":
        points = p.getClosestPoints(body, body, CAP_M, linkIndexA=key[0], linkIndexB=key[1], physicsClientId=client)
    elif kind == "held_links":
        points = p.getClosestPoints(checker.held.body, body, CAP_M, linkIndexB=key, physicsClientId=client)
    elif kind == "held":
        points = [pt for o in checker.obstacles for pt in p.getClosestPoints(checker.held.body, o, CAP_M,
                                                                             physicsClientId=client)]
    else:
        points = [pt for o in checker.obstacles for pt in p.getClosestPoints(body, o, CAP_M, linkIndexA=key,
                                                                             physicsClientId=client)]
    return min([CAP_M, *(pt[8] for pt in points)])


def _near_shelf(world, checker, count: int, seed: int) -> list[np.ndarray]:
    """Seeded free configurations, half uniform, half around side pregrasps of the display's items."""
    robot = world.robot
    lower, upper = robot.arm_limits()
    rng = np.random.default_rng(seed)
    ik = InverseKinematics(world.client, robot.body, robot.arm_joints, robot.ee_link, (lower, upper),
                           ready_q=robot.ready_configuration)
    anchors = []
    with checker.preserved_state():
        for item in ("coffee_can_1", "soup_can_1"):
            centre = np.asarray(world.ground_truth_pose(item).position) + np.array([-0.1, 0.0, 0.0])
            q = ik.solve(Pose(tuple(centre), (0.5, 0.5, 0.5, 0.5)), seeds=[robot.ready_configuration])
            if q is not None:
                anchors.append(q)
        found = []
        while len(found) < count:
            q = (rng.uniform(lower, upper) if len(found) % 2 or not anchors else
                 np.clip(anchors[len(found) % len(anchors)] + rng.normal(0.0, 0.2, 7), lower, upper))
            if checker.is_valid(q):
                found.append(q)
    return found


def _assert_bounds_below_pybullet(world, checker, count: int, seed: int) -> int:
    bounds = sphere_bounds(SphereChecker(checker))
    assert bounds.targets() is not None  # every checked body and pair is bounded
    compared = 0
    with checker.preserved_state():
        for q in _near_shelf(world, checker, count, seed):
            found = bounds.distances(q)
            checker.set_configuration(q)
            for (kind, key), bound in found.items():
                true = _measured(checker, kind, key)
                if true < CAP_M:
                    compared += 1
                    assert bound <= true, f"{kind} {key} at {q}: bound {bound:.4f} m above PyBullet's {true:.4f} m"
    return compared


def test_bounds_never_exceed_pybullet_distances_near_the_shelf(grocery):
    robot = grocery.robot
    checker = CollisionChecker(grocery.client, robot.body, robot.arm_joints, obstacles=grocery.obstacle_bodies())
    assert _assert_bounds_below_pybullet(grocery, checker, 150, seed=3) > 1000


def test_bounds_of_a_held_object_never_exceed_pybullet_distances(grocery):
    robot = grocery.robot
    item = grocery.body_of("soup_can_1")
    held = HeldObject(item, robot.hand_link, Pose((0.0, 0.0, 0.1), (0.0, 0.0, 0.0, 1.0)))
    checker = CollisionChecker(grocery.client, robot.body, robot.arm_joints, held=held,
                               obstacles=[b for b in grocery.obstacle_bodies() if b != item])
    bounds = sphere_bounds(SphereChecker(checker))
    assert ("held", None) in bounds.targets()
    assert _assert_bounds_below_pybullet(grocery, checker, 80, seed=4) > 500


def test_a_graze_is_refused_on_pybullets_distances_with_bounds(graze):  # noqa: F811
    qa, qb, checker, cube = graze
    edge = certify_edge(checker, qa, qb, bounds=sphere_bounds(SphereChecker(checker)))
    assert not edge.certified and edge.reason == "clearance" and cube in edge.blocking
    assert edge.min_clearance_m < 1e-3


def test_bounded_certification_agrees_with_pybullet_and_asks_it_far_less(grocery):
    robot = grocery.robot
    checker = CountingChecker(grocery.client, robot.body, robot.arm_joints, obstacles=grocery.obstacle_bodies())
    bounds = sphere_bounds(SphereChecker(checker))
    starts = _near_shelf(grocery, checker, 80, seed=5)
    rng = np.random.default_rng(6)
    lower, upper = robot.arm_limits()
    edges = [(qa, np.clip(qa + rng.normal(0.0, 0.25, 7), lower, upper)) for qa in starts]
    with checker.preserved_state():
        edges = [(qa, qb) for qa, qb in edges if checker.is_valid(qb)]
    verdicts = {}
    for label, options in (("pybullet", {}), ("bounds", {"bounds": bounds})):
        checker.clearance_queries = 0
        verdicts[label] = [certify_edge(checker, qa, qb, **options).certified for qa, qb in edges]
        verdicts[label + " queries"] = checker.clearance_queries
    assert sum(verdicts["bounds"]) >= 0.9 * sum(verdicts["pybullet"]) > 20
    for (qa, qb), certified in zip(edges, verdicts["bounds"]):
        if certified:
            assert not fine_check(checker, [qa, qb]), (qa, qb)
    assert verdicts["bounds queries"] < 0.05 * verdicts["pybullet queries"]


def test_a_margin_beyond_the_checkers_is_certified_on_pybullet_distances(scene):
    checker = CountingChecker(scene.client, scene.robot, scene.joints, obstacles=scene.obstacles)
    bounds = sphere_bounds(SphereChecker(checker))
    qa = scene.ready_q
    qb = scene.ready_q + np.array([0.4, 0.2, 0.0, 0.2, 0.0, -0.2, 0.3])
    plain = certify_edge(checker, qa, qb, margin_m=0.01)
    queries = checker.clearance_queries
    bounded = certify_edge(checker, qa, qb, margin_m=0.01, bounds=bounds)
    # the sphere model leaves out primitives beyond the checker's own margin: no bounds for 1 cm
    assert bounded.certified == plain.certified and bounded.checks == plain.checks
    assert checker.clearance_queries - queries == plain.checks
