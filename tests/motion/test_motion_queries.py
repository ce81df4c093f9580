"""The motion benchmark's query sets come from the scene (nothing by id), and its summary
counts what the judge passed (evaluation/motion/queries.py, evaluation/motion/outcomes.py)."""

from __future__ import annotations

import numpy as np
import pytest

import sim
from evaluation.motion.outcomes import Outcome, path_ratio, summary
from evaluation.motion.queries import cross_queries
from evaluation.motion.world import back_items, display_shelf, front_items


@pytest.fixture(scope="module")
def scene():
    return sim.load_scene("grocery")


def test_the_shelf_is_the_display_and_its_front_row_stands_foremost(scene):
    shelf = display_shelf(scene)
    assert "display" in shelf.roles
    fronts = front_items(scene)
    foremost = max(i.placement.offset[0] for i in scene.items_on(shelf.id))
    assert fronts and all(i.placement.on == shelf.id and i.placement.offset[0] == foremost for i in fronts)


def test_back_row_items_stand_behind_a_front_item_on_their_board(scene):
    pairs = back_items(scene)
    fronts = {i.id for i in front_items(scene)}
    assert pairs
    for back, front in pairs:
        assert front.id in fronts and back.id not in fronts
        assert back.placement.level == front.placement.level
        assert back.placement.offset[0] < front.placement.offset[0]
        assert abs(back.placement.offset[1] - front.placement.offset[1]) < (back.size[1] + front.size[1]) / 2


def test_cross_queries_join_pregrasps_on_different_boards_and_repeat_from_their_seed():
    pregrasps = {f"item_{k}": (k % 3, np.full(7, float(k))) for k in range(6)}
    first = cross_queries(pregrasps, (1, 2), 5, seed=7)
    assert len(first) == 5 and [q.name for q in first] == [q.name for q in cross_queries(pregrasps, (1, 2), 5, seed=7)]
    for query in first:
        (segment,) = query.segments
        a, b = query.name.split(" -> ")
        assert pregrasps[a][0] != pregrasps[b][0]
        assert np.array_equal(segment.start, pregrasps[a][1]) and np.array_equal(segment.goal, pregrasps[b][1])
    assert len(cross_queries(pregrasps, (1, 2), 100, seed=7)) == 24  # every ordered pair across boards, once


def test_summary_counts_validated_apart_from_claimed():
    outcomes = [Outcome("a #0", True, True, 0.1, 10, 2.0), Outcome("b #0", True, False, 0.3, 30, 9.0),
                Outcome("c #0", False, False, 0.2, 40, 0.0)]
    figures = summary(outcomes)
    assert figures["success_claimed"] == pytest.approx(2 / 3)
    assert figures["success_validated"] == pytest.approx(1 / 3)
    assert figures["path_rad"] == 2.0  # only the validated path's length
    assert figures["median_s"] == pytest.approx(0.2)
    assert figures["checks_per_s"] == pytest.approx(80 / 0.6)
    assert figures["not_validated"] == ["b #0", "c #0"]


def test_path_ratio_compares_the_same_query_seeds_only():
    ours = [Outcome("a #0", True, True, 0.1, 1, 3.0), Outcome("b #0", True, True, 0.1, 1, 9.0)]
    peer = [Outcome("a #0", True, True, 1.0, 1, 2.0), Outcome("b #0", True, False, 1.0, 1, 1.0)]
    assert path_ratio(ours, peer) == pytest.approx(1.5)
    assert path_ratio(ours, []) is None
