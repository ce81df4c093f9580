"""The PyBullet collision checker: obstacles, self collisions, held objects, state restoration."""

from __future__ import annotations

import numpy as np
import pybullet as p

from core.geometry import Pose
from motion import HeldObject


def _q_at(scene, position, orientation=None):
    q = scene.ik().solve(Pose(position, orientation or scene.down))
    assert q is not None, f"test set-up: {position} should be reachable"
    return q


def test_ready_configuration_is_free(scene):
    checker = scene.checker()
    assert checker.is_valid(scene.ready_q)
    assert checker.colliding_bodies(scene.ready_q) == set()
    assert checker.checks == 2


def test_hand_in_the_shelf_board_names_the_board(scene):
    checker = scene.checker()
    q = _q_at(scene, (0.55, 0.25, 0.3))  # grasp point inside the board
    assert not checker.is_valid(q)
    assert checker.colliding_bodies(q) == {scene.shelf}


def test_self_collision_is_reported_as_the_robot(scene):
    checker = scene.checker(obstacles=[])
    rng = np.random.default_rng(3)
    folded = next(q for q in rng.uniform(*scene.limits, size=(500, 7)) if checker.colliding_bodies(q))
    assert checker.colliding_bodies(folded) == {scene.robot}
    assert scene.checker(obstacles=[], self_collision=False).is_valid(folded)


def test_adjacent_and_rigidly_attached_links_are_not_pairs(scene):
    pairs = set(scene.checker().self_pairs)
    assert (5, 6) not in pairs  # link6-link7: adjacent
    assert (8, 9) not in pairs and (9, 10) not in pairs  # hand and fingers never move relative to each other
    assert (0, 2) in pairs and (2, 8) in pairs


def test_held_box_extends_the_robot(scene):
    q = _q_at(scene, (0.55, 0.25, 0.38))  # 7 cm above the board top: free
    assert scene.checker().is_valid(q)
    box = scene.box((2.0, 2.0, 2.0), (0.03, 0.03, 0.1))  # reaches 3 cm into the board
    try:
        held = HeldObject(box, scene.grasp_link, Pose((0.0, 0.0, 0.0)))  # box centred on the grasp point
        with_box = scene.checker(held=held)
        assert with_box.colliding_bodies(q) == {scene.shelf}
        assert with_box.is_valid(scene.ready_q)
    finally:
        p.removeBody(box, physicsClientId=scene.client)


def test_margin_makes_near_misses_collide(scene):
    q = _q_at(scene, (0.55, 0.25, 0.38))
    assert scene.checker().is_valid(q)
    assert not scene.checker(margin=0.1).is_valid(q)


def test_preserved_state_restores_joints(scene):
    checker = scene.checker()
    before = checker.configuration()
    with checker.preserved_state():
        checker.set_configuration(np.zeros(7))
    np.testing.assert_allclose(checker.configuration(), before)


def test_agrees_with_brute_force_closest_points(scene):
    """The AABB pre-filter must never hide a collision that the narrow phase sees."""
    checker = scene.checker(self_collision=False)
    rng = np.random.default_rng(11)
    for q in rng.uniform(*scene.limits, size=(200, 7)):
        checker.set_configuration(q)
        brute = {o for o in scene.obstacles if p.getClosestPoints(scene.robot, o, 0.0, physicsClientId=scene.client)}
        assert checker.colliding_bodies(q) == brute
