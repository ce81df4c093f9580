"""Scene ids equal to PDDL names end to end: the order is delivered."""

from __future__ import annotations

from pathlib import Path

import knowplan

SCENE = Path(__file__).parent / "scenes" / "reserved_ids.yaml"


def test_an_item_called_item_is_delivered_in_a_scene_with_an_item_called_on():
    report = knowplan.plan_and_execute("(on item counter_1)", scene=SCENE, seed=0)
    assert report.success, report.summary_text()
    actions = [a.action for a in report.actions]
    assert "PickObject(robot_1, item, display_1)" in actions, actions
    assert actions[-1] == "ReleaseObject(robot_1, item, counter_1)", actions
    assert not [a for a in actions if "obj_" in a], actions  # no planner symbol leaks out
