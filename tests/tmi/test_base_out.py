"""A base move that starts too close to furniture for the disc model (a viewpoint of FindObj
brought it there): out to the nearest free pose first, never nearer the furniture, then the
global plan. It was one straight line to the far staging pose, which crossed the rack
between them (a generated store: every move after a look beside a rack ran into it)."""

from __future__ import annotations

import numpy as np

from motion import BasePlanner, Footprint
from tmi.actions.move_base import out_then_plan
from tmi.params import TmiParams

RADIUS = 0.36
#: a rack the base stands 0.2 m from (its front faces -y) and a shelf between it and the goal
RACK = Footprint(0.0, 0.0, 0.0, 0.9, 0.4)
SHELF = Footprint(-1.5, -1.2, 0.0, 0.4, 1.4)
START = np.array([0.0, -0.4, np.pi / 2])   # facing the rack, 0.2 m from it
STAGING = np.array([-3.0, -1.2, 0.0])      # beyond the shelf


def _planner() -> BasePlanner:
    return BasePlanner([RACK, SHELF], RADIUS, (-5.0, 5.0, -5.0, 5.0), seed=3, max_checks=20000)


def _clearance(xy) -> float:
    return min(f.distance(xy[0], xy[1]) for f in (RACK, SHELF))


def test_the_straight_line_to_the_staging_pose_crosses_the_shelf():
    assert not _planner().is_valid(*START[:2])
    assert not _planner().approach_path(START, STAGING).solved  # what the move did before


def test_out_first_then_around_the_shelf():
    result = out_then_plan(_planner(), START, STAGING, TmiParams())
    assert result.solved, result.status
    path = np.asarray(result.path)
    assert np.allclose(path[0], START) and np.allclose(path[-1][:2], STAGING[:2], atol=1e-6)
    clear = [_clearance(state[:2]) for state in path]
    assert min(clear) >= _clearance(START[:2]) - 1e-6          # never nearer anything than at the start
    first_free = next(i for i, c in enumerate(clear) if c >= RADIUS)
    assert all(c >= RADIUS - 1e-6 for c in clear[first_free:])  # once free, the disc stays free
