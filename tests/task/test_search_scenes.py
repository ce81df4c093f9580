"""Scenario 2 end to end in PyBullet: an item not where it is believed."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.paths import PDDL_DIR
from knowplan.engine import Engine

GROCERY = PDDL_DIR.parent / "scenes" / "grocery.yaml"
CAN = "placement: {on: display_1, level: 1, offset: [0.09, 0.0]}}"
PLACES = {  # where coffee_can_1 truly is; the KB still believes it on display_1
    "storage": "placement: {on: storage_1, level: 1, offset: [0.09, 0.18]}, believed_at: display_1}",
    "nowhere": "pose: {x: 6.0, y: 6.0, z: 0.065, yaw: 0.0}, believed_at: display_1}",
}


def _scene(tmp_path: Path, where: str) -> Path:
    text = GROCERY.read_text()
    assert CAN in text
    path = tmp_path / f"grocery_{where}.yaml"
    path.write_text(text.replace(CAN, PLACES[where]))
    return path


@pytest.mark.parametrize("planner", ["pyperplan"])
def test_item_in_the_storage_is_found_there_and_delivered(tmp_path, planner):
    with Engine(_scene(tmp_path, "storage"), planner=planner) as engine:
        engine.post_goal("(on coffee_can_1 counter_1)")
        report = engine.run(until_idle=False)
        actions = [a.action for a in report.actions]
        assert report.success, report.summary_text()
        assert [a for a in actions if a.startswith("FindObj")] == [
            "FindObj(robot_1, coffee_can_1, display_1)", "FindObj(robot_1, coffee_can_1, storage_1)"]
        assert actions[2] == "MoveBase(robot_1, display_1, storage_1)"  # straight there, no detour
        assert engine.kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]


@pytest.mark.parametrize("planner", ["fast-downward"])
def test_item_in_neither_place_ends_at_the_counter_empty_handed(tmp_path, planner):
    with Engine(_scene(tmp_path, "nowhere"), planner=planner) as engine:
        # scenario 2 as written: viewpoints, storage, give up (moving display items aside to
        # look behind them is covered by test_search.py; here it would only add minutes)
        engine.manager.max_uncover = 0
        engine.post_goal("(on coffee_can_1 counter_1)")
        report = engine.run(until_idle=False)
        assert not report.success and report.status == "GAVE_UP"
        assert "coffee_can_1 not found at counter_1, display_1, storage_1" in report.message
        assert engine.kb.ask("robot_at", "robot_1", "counter_1") == [{}]
        assert engine.kb.ask("grasped_by", "I", "H") == []
        finds = [a.action for a in report.actions if a.action.startswith("FindObj")]
        assert [f.split(", ")[-1] for f in finds][-1] == "counter_1)"  # every furniture searched, the counter last
