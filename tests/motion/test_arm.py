"""OMPL joint-space planning over every registered planner, statuses, reproducibility, held objects."""

from __future__ import annotations

import numpy as np
import pytest

from kb.errors import BackendError
from kb.geometry import Pose
from planners.motion import ArmMotionPlanner, HeldObject, MotionStatus, planner_names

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
    planner = ArmMotionPlanner(scene.checker(margin=0.01), time_limit=2.0, seed=1)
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
    ArmMotionPlanner(checker, time_limit=1.0).plan(*around_wall)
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
    result = ArmMotionPlanner(scene.checker(), planner=name, time_limit=1.0, seed=2).plan(start, goal)
    assert result.solved, f"{name}: {result.status}"
    assert result.planner == name
    verifier = scene.checker()
    assert all(verifier.is_valid(q) for q in result.path)


def test_seeded_runs_are_reproducible(scene, around_wall):
    def run(seed):
        return ArmMotionPlanner(scene.checker(), time_limit=2.0, seed=seed).plan(*around_wall)

    first, again, other = run(5), run(5), run(6)
    assert first.solved and again.solved and other.solved
    assert len(first.path) == len(again.path)
    np.testing.assert_allclose(np.array(first.path), np.array(again.path))
    assert first.validity_checks == again.validity_checks
    assert len(first.path) != len(other.path) or not np.allclose(np.array(first.path), np.array(other.path))


def test_held_box_invalidates_a_plan_that_was_valid_without_it(scene):
    start = scene.ready_q
    low = _q(scene, (0.55, 0.25, 0.38))  # 7 cm above the board
    free = ArmMotionPlanner(scene.checker(), time_limit=1.0).plan(start, low)
    assert free.solved
    box = scene.box((2.0, 2.0, 2.0), (0.03, 0.03, 0.1))
    try:
        checker = scene.checker(held=HeldObject(box, scene.grasp_link, Pose()))
        assert not all(checker.is_valid(q) for q in free.path)
        held = ArmMotionPlanner(checker, time_limit=1.0).plan(start, low)
        assert held.status is MotionStatus.GOAL_IN_COLLISION and held.colliding_at_goal == {scene.shelf}
    finally:
        p.removeBody(box, physicsClientId=scene.client)


def test_bad_inputs_are_rejected(scene):
    with pytest.raises(ValueError, match="time_limit"):
        ArmMotionPlanner(scene.checker(), time_limit=0)
    with pytest.raises(ValueError, match="7 joint values"):
        ArmMotionPlanner(scene.checker()).plan([0.0] * 3, scene.ready_q)
