"""The paper's comprehensive tests (section IV.D) on the grocery store and the tabletop."""

from __future__ import annotations

from knowplan.engine import plan_and_execute


def test_a_coffee_can_order_runs_figure_17a_and_the_graph_follows_figure_15(engine_factory, edges_of):
    engine = engine_factory("grocery")
    graph_after: dict[str, set] = {}
    engine.action_hooks.append(lambda record: graph_after.setdefault(record.name, edges_of(engine, "coffee_can_1")))
    engine.post_goal("(on coffee_can_1 counter_1)")
    report = engine.run(until_idle=False)

    assert report.success, report.summary_text()
    assert [a.name for a in report.actions] == ["MoveBase", "FindObj", "MoveBase", "PickObject", "MoveBase",
                                                "ReleaseObject"]
    assert report.actions[2].args[-1] == "coffee_can_1"  # the second MoveBase goes closer to the target
    assert ("on_physical", "coffee_can_1", "display_1") in graph_after["FindObj"]
    assert ("grasped_by", "coffee_can_1", "hand_1") in graph_after["PickObject"]
    assert not any(edge[0] == "on_physical" for edge in graph_after["PickObject"])
    assert ("on_physical", "coffee_can_1", "counter_1") in edges_of(engine, "coffee_can_1")
    assert not any(edge[0] == "grasped_by" for edge in edges_of(engine, "coffee_can_1"))
    assert engine.kb.ask("robot_at", "robot_1", "counter_1") == [{}]
    assert report.timings["motion"] > 0 and report.timings["task"] > 0 and report.timings["execution"] > 0
    assert ["coffee_can_1", "counter_1"] in report.final_state["relations"]["on_physical"]


def test_every_action_carries_its_annotation_and_motions_and_leaves_a_snapshot(tmp_path):
    report = plan_and_execute("(on coffee_can_1 counter_1)", scene="grocery", seed=1, snapshots=tmp_path)
    assert report.success
    snapshots = sorted(tmp_path.glob("*.png"))
    assert [path.name for path in snapshots][:2] == ["000_MoveBase.png", "001_FindObj.png"]
    assert len(snapshots) == len(report.actions)
    assert all(path.stat().st_size > 10_000 for path in snapshots)  # a rendered image, not an empty file
    pick = next(a for a in report.actions if a.name == "PickObject")
    assert pick.annotation == "I am picking up coffee_can_1 from display_1"
    assert pick.motions and all("status" in motion for motion in pick.motions)
    assert pick.tries >= 1


def test_a_goal_already_true_gives_a_successful_empty_report(engine_factory):
    engine = engine_factory("grocery")
    engine.post_goal("(on coffee_can_1 counter_1)")
    assert engine.run(until_idle=False).success
    engine.post_goal("(on coffee_can_1 counter_1)")
    again = engine.run(until_idle=False)
    assert again.success and again.actions == []


def test_an_occluded_target_is_reached_by_relocating_the_occluder_first(engine_factory):
    """Figure 19a: the item in front is moved to an empty slot of the same shelf."""
    engine = engine_factory("grocery")
    engine.post_goal("(on tea_box_1 counter_1)")
    report = engine.run(until_idle=False)

    assert report.success, report.summary_text()
    blocked = [f for f in report.failures if f.cause == "BLOCKED_BY"]
    assert blocked and "coffee_can_1" in blocked[0].objects
    names = [a.action for a in report.actions if a.success]
    relocate = names.index("PickObject(robot_1, coffee_can_1, display_1)")
    assert names[relocate + 1].startswith("ReleaseAside(robot_1, coffee_can_1, display_1")
    assert names.index("PickObject(robot_1, tea_box_1, display_1)") > relocate
    assert engine.kb.ask("on_physical", "coffee_can_1", "display_1") == [{}]
    assert engine.kb.ask("on_physical", "tea_box_1", "counter_1") == [{}]
