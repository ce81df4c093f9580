"""SE2 base planning around inflated furniture footprints, and the straight local approach."""

from __future__ import annotations

import math

import numpy as np
import pytest

from core.errors import BackendError, DomainError
from motion import BasePlanner, Footprint, MotionStatus

TABLE = Footprint(0.0, 0.0, math.radians(20), 1.0, 2.0, body=42)


def _planner(**kwargs):
    return BasePlanner([TABLE], 0.35, (-3.0, 3.0, -3.0, 3.0), **kwargs)


def test_goes_around_the_table():
    planner = _planner(seed=1)
    result = planner.plan((-1.5, 0.0, 0.0), (1.5, 0.0, math.pi))
    assert result.solved
    assert np.allclose(result.path[0], (-1.5, 0.0, 0.0)) and np.allclose(result.path[-1], (1.5, 0.0, math.pi))
    for a, b in zip(result.path, result.path[1:]):
        for t in np.linspace(0, 1, 6):
            x, y = a[:2] + t * (b[:2] - a[:2])
            assert TABLE.distance(x, y) >= 0.35 - 1e-6
    assert max(abs(s[1]) for s in result.path) > 0.9  # it had to leave the straight line


def test_goal_inside_the_inflated_footprint_names_it():
    result = _planner().plan((-1.5, 0.0, 0.0), (0.7, 0.0, 0.0))
    assert result.status is MotionStatus.GOAL_IN_COLLISION and result.colliding_at_goal == {42}


def test_start_in_collision():
    assert _planner().plan((0.0, 0.0, 0.0), (1.5, 0.0, 0.0)).status is MotionStatus.START_IN_COLLISION


def test_seeded_base_plans_repeat():
    a = _planner(seed=4).plan((-1.5, 0.0, 0.0), (1.5, 0.0, 0.0))
    _planner(seed=5).plan((-1.5, 0.5, 0.0), (1.5, -0.5, 0.0))  # an unrelated query in between
    b = _planner(seed=4).plan((-1.5, 0.0, 0.0), (1.5, 0.0, 0.0))
    assert a.solved and np.array_equal(np.array(a.path), np.array(b.path))
    assert a.validity_checks == b.validity_checks


def test_spent_base_budget_is_budget_exhausted():
    planner = _planner(max_checks=40, seed=1)
    result = planner.plan((-1.5, 0.0, 0.0), (1.5, 0.0, math.pi))
    assert result.status is MotionStatus.BUDGET_EXHAUSTED and not result.path
    assert 40 <= result.validity_checks <= 40 + 5 and result.validity_checks == planner.checks


def test_base_checks_are_exact_and_bounded():
    planner = _planner(seed=2, max_checks=5000, simplify_checks=1000)
    result = planner.plan((-1.5, 0.0, 0.0), (1.5, 0.0, math.pi))
    assert result.solved and result.validity_checks == planner.checks
    assert result.validity_checks <= 5000 + 1000 + 2000  # simplification stops between bounded steps


def test_bad_budgets_are_rejected_and_seconds_are_no_limit():
    with pytest.raises(DomainError, match="max_checks: expected a whole number of validity checks >= 1, got 0"):
        _planner(max_checks=0)
    with pytest.raises(TypeError):
        _planner(time_limit=0.5)


def test_approach_reaches_the_front_in_small_steps():
    front = (TABLE.x + math.cos(TABLE.yaw) * 0.6, TABLE.y + math.sin(TABLE.yaw) * 0.6, TABLE.yaw + math.pi)
    start = (TABLE.x + math.cos(TABLE.yaw) * 0.9, TABLE.y + math.sin(TABLE.yaw) * 0.9, TABLE.yaw + math.pi)
    result = _planner().approach_path(start, front, step=0.02)
    assert result.solved and np.allclose(result.path[-1], front)
    assert max(np.linalg.norm(b[:2] - a[:2]) for a, b in zip(result.path, result.path[1:])) <= 0.02 + 1e-9
    into = _planner().approach_path(start, (TABLE.x, TABLE.y, 0.0))
    assert into.status is MotionStatus.PATH_IN_COLLISION or into.status is MotionStatus.GOAL_IN_COLLISION
    assert into.colliding_at_goal == {42}


def test_unknown_base_planner():
    with pytest.raises(BackendError, match="known: .*RRTConnect"):
        _planner(planner="Dijkstra")
