"""Know before trying (issue 25): a hand pose whose hand itself lies inside a fixed board is
answered "every solution collides" after the first solution, not after every IK seed; a
movable box there leaves the search as it was (its solutions may name it as the blocker)."""

from __future__ import annotations

import numpy as np
import pybullet as p

from core.geometry import Pose

INSIDE_THE_BOARD = (0.55, 0.25, 0.3)   # the conftest shelf board: 0.3 m high, 2 cm thick


def _solve(scene, checker, pose):
    ik = scene.ik(checker)
    checks = checker.checks
    q = ik.solve(pose, rng=np.random.default_rng(0), collision_free=True)
    return q, ik.report, checker.checks - checks


def test_a_hand_inside_a_fixed_board_ends_the_search_at_the_first_solution(scene):
    checker = scene.checker()
    checker.refresh()
    q, report, checks = _solve(scene, checker, Pose(INSIDE_THE_BOARD, scene.down))
    assert q is None and report.hand_blocked
    assert report.reachable == 1 and report.solution_hits == [frozenset({scene.shelf})]
    assert checks == 1                                   # every seed checked one before


def test_a_hand_clear_of_the_board_is_not_blocked(scene):
    checker = scene.checker()
    checker.refresh()
    q, report, _ = _solve(scene, checker, Pose((0.45, 0.25, 0.45), scene.down))
    assert q is not None and not report.hand_blocked


def test_a_movable_box_around_the_hand_does_not_end_the_search(scene):
    box = scene.box((0.35, -0.3, 0.45), (0.05, 0.05, 0.05), mass=0.2)   # a movable item, not furniture
    try:
        checker = scene.checker(obstacles=scene.obstacles + [box])
        checker.refresh()
        q, report, checks = _solve(scene, checker, Pose((0.35, -0.3, 0.45), scene.down))
        assert q is None and not report.hand_blocked
        assert report.reachable > 1 and checks > 1 and all(box in hits for hits in report.solution_hits)
    finally:
        p.removeBody(box, physicsClientId=scene.client)


def test_the_hand_check_allows_for_the_ik_tolerance(scene):
    """A hand that grazes the board by less than two solutions can differ is not proof."""
    checker = scene.checker()
    checker.refresh()
    ik = scene.ik(checker)
    q = ik.solve(Pose(INSIDE_THE_BOARD, scene.down), rng=np.random.default_rng(0))
    assert q is not None
    assert scene.shelf in checker.hand_hits(q, scene.grasp_link)
    assert scene.shelf not in checker.hand_hits(q, scene.grasp_link, position_slack=0.5)
