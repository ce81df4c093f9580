"""OMPL joint-space planning over every registered planner, statuses, budgets, reproducibility, held objects."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from core.errors import BackendError
from core.geometry import Pose
from motion import DEFAULT_MAX_CHECKS, ArmMotionPlanner, BasePlanner, HeldObject, MotionStatus, planner_names

import pybullet as p


def _q(scene, position):
    q = scene.ik(scene.checker()).solve(Pose(position, scene.down), collision_free=True)
    assert q is not None, f"test set-up: {position} should be reachable and free"
    return q


@pytest.fixture(scope="module")
def around_wall(scene):
    """Grasp points left and right of the wall, 15 cm above the board: the wall is in the way."""
    return _q(scene, (0.5, 0.25, 0.45)), _q(scene, (0.5, -0.25, 0.45))


def _fine_states(path, step=0.01):
    for a, b in zip(path, path[1:]):
        count = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        for t in np.linspace(0.0, 1.0, count + 1):
            yield a + t * (b - a)


def test_path_around_the_wall_is_collision_free_at_a_fine_step(scene, around_wall):
    # plan with a 1 cm margin, verify with none at 0.01 rad: discretisation cannot hide a hit
    planner = ArmMotionPlanner(scene.checker(margin=0.01), max_checks=20000, seed=1)
    start, goal = around_wall
    result = planner.plan(start, goal)
    assert result.solved, result.status
    np.testing.assert_allclose(result.path[0], start)
    np.testing.assert_allclose(result.path[-1], goal)
    assert result.validity_checks > 0 and result.planner == "RRTConnect"
    verifier = scene.checker()
    bad = [q for q in _fine_states(result.path) if not verifier.is_valid(q)]
    assert not bad, f"{len(bad)} interpolated states collide"
    steps = [np.linalg.norm(b - a) for a, b in zip(result.path, result.path[1:])]
    assert max(steps) <= planner.interpolation_step + 1e-9


def test_planning_restores_the_robot_state(scene, around_wall):
    checker = scene.checker()
    checker.set_configuration(scene.ready_q)
    ArmMotionPlanner(checker, max_checks=10000).plan(*around_wall)
    np.testing.assert_allclose(checker.configuration(), scene.ready_q)


def test_start_in_collision(scene, around_wall):
    inside = scene.ik().solve(Pose((0.55, 0.25, 0.3), scene.down))
    result = ArmMotionPlanner(scene.checker()).plan(inside, around_wall[1])
    assert result.status is MotionStatus.START_IN_COLLISION and not result.solved


def test_goal_in_collision_names_the_body(scene, around_wall):
    inside = scene.ik().solve(Pose((0.55, 0.25, 0.3), scene.down))
    result = ArmMotionPlanner(scene.checker()).plan(around_wall[1], inside)
    assert result.status is MotionStatus.GOAL_IN_COLLISION
    assert result.colliding_at_goal == {scene.shelf}


def test_unknown_planner_lists_the_known_ones(scene):
    with pytest.raises(BackendError) as error:
        ArmMotionPlanner(scene.checker(), planner="NoSuchPlanner")
    message = str(error.value)
    assert "NoSuchPlanner" in message
    assert all(name in message for name in planner_names())


def test_rrtconnect_is_registered_and_names_are_real_classes():
    import ompl.geometric as og

    assert "RRTConnect" in planner_names() and "PRM" in planner_names()
    assert all(hasattr(og, name) for name in planner_names())


@pytest.mark.parametrize("name", planner_names())
def test_every_planner_solves_an_easy_query(scene, name):
    start = scene.ready_q
    goal = scene.ready_q + np.array([0.4, 0.2, 0.0, 0.2, 0.0, -0.2, 0.3])
    result = ArmMotionPlanner(scene.checker(), planner=name, max_checks=10000, seed=2).plan(start, goal)
    assert result.solved, f"{name}: {result.status}"
    assert result.planner == name
    verifier = scene.checker()
    assert all(verifier.is_valid(q) for q in result.path)


def test_seeded_runs_are_reproducible(scene, around_wall):
    def run(seed):
        return ArmMotionPlanner(scene.checker(), max_checks=20000, seed=seed).plan(*around_wall)

    first, again, other = run(5), run(5), run(6)
    assert first.solved and again.solved and other.solved
    assert np.array_equal(np.array(first.path), np.array(again.path))
    assert first.validity_checks == again.validity_checks
    assert len(first.path) != len(other.path) or not np.allclose(np.array(first.path), np.array(other.path))


def _same(a, b) -> bool:
    return a.status is b.status and a.validity_checks == b.validity_checks and np.array_equal(
        np.array(a.path), np.array(b.path))


def test_same_seed_same_path_after_unrelated_queries_and_under_load(scene, around_wall):
    def run(seed, **options):
        return ArmMotionPlanner(scene.checker(), seed=seed, try_direct=False, **options).plan(*around_wall)

    first = run(11)
    assert first.solved
    # unrelated queries in between: other seeds, another planner, a budget that runs out, a base query
    run(12), run(13, planner="PRM"), run(14, max_checks=200)
    BasePlanner([(0.0, 0.0, 0.0, 1.0, 1.0)], 0.3, (-3.0, 3.0, -3.0, 3.0), seed=3).plan((-2, 0, 0), (2, 0, 0))
    assert _same(first, run(11))
    # two busy processes on a two-core machine: a check budget, unlike seconds, does not care
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        loaded = run(11)
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
    assert _same(first, loaded)


def test_spent_budget_is_budget_exhausted_with_the_checks_counted(scene, around_wall):
    checker = scene.checker()
    before = checker.checks
    result = ArmMotionPlanner(checker, max_checks=300, try_direct=False, seed=1).plan(*around_wall)
    assert result.status is MotionStatus.BUDGET_EXHAUSTED and not result.solved and not result.path
    assert 300 <= result.validity_checks <= 300 + 10  # checks past the budget are refused, not run
    assert result.validity_checks == checker.checks - before


def test_validity_checks_are_exact_for_a_solved_query(scene, around_wall):
    checker = scene.checker()
    before = checker.checks
    result = ArmMotionPlanner(checker, seed=2).plan(*around_wall)
    assert result.solved and 0 < result.validity_checks <= DEFAULT_MAX_CHECKS + 2000  # + the bounded shortcut
    assert result.validity_checks == checker.checks - before


def test_the_safety_net_alone_reports_timeout(scene, around_wall):
    result = ArmMotionPlanner(scene.checker(), safety_time_s=1e-9, try_direct=False).plan(*around_wall)
    assert result.status is MotionStatus.TIMEOUT


def test_held_box_invalidates_a_plan_that_was_valid_without_it(scene):
    start = scene.ready_q
    low = _q(scene, (0.55, 0.25, 0.38))  # 7 cm above the board
    free = ArmMotionPlanner(scene.checker(), max_checks=10000).plan(start, low)
    assert free.solved
    box = scene.box((2.0, 2.0, 2.0), (0.03, 0.03, 0.1))
    try:
        checker = scene.checker(held=HeldObject(box, scene.grasp_link, Pose()))
        assert not all(checker.is_valid(q) for q in free.path)
        held = ArmMotionPlanner(checker, max_checks=10000).plan(start, low)
        assert held.status is MotionStatus.GOAL_IN_COLLISION and held.colliding_at_goal == {scene.shelf}
    finally:
        p.removeBody(box, physicsClientId=scene.client)


def test_bad_inputs_are_rejected(scene):
    with pytest.raises(ValueError, match="max_checks"):
        ArmMotionPlanner(scene.checker(), max_checks=0)
    with pytest.raises(ValueError, match="max_checks"):
        ArmMotionPlanner(scene.checker(), max_checks=2.5)
    with pytest.raises(ValueError, match="safety_time_s"):
        ArmMotionPlanner(scene.checker(), safety_time_s=0)
    with pytest.raises(TypeError, match="time_limit"):
        ArmMotionPlanner(scene.checker(), time_limit=0.5)  # the seconds limit is gone
    with pytest.raises(ValueError, match="7 joint values"):
        ArmMotionPlanner(scene.checker()).plan([0.0] * 3, scene.ready_q)
