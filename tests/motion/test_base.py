"""SE2 base planning around inflated furniture footprints, and the straight local approach."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kb.errors import BackendError
from planners.motion import BasePlanner, Footprint, MotionStatus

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
    b = _planner(seed=4).plan((-1.5, 0.0, 0.0), (1.5, 0.0, 0.0))
    np.testing.assert_allclose(np.array(a.path), np.array(b.path))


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
