"""The execution report: live JSON Lines, read back, torn last line tolerated."""

from __future__ import annotations

import json

from knowplan.report import ActionRecord, ExecutionReport, FailureRecord
from planners.actions import Action, Cause, Outcome


def _outcome(name: str, success: bool = True, cause: Cause | None = None) -> Outcome:
    action = Action(name, ("robot_1", "coffee_can_1", "display_1"), f"I am doing {name}")
    return Outcome(action, success, cause=cause, objects=("cookie_box_2",) if cause else (),
                   motions=[{"kind": "approach", "status": "SOLVED", "time_s": 0.1}], timings={"motion": 0.1})


def test_records_are_appended_while_the_run_goes(tmp_path):
    path = tmp_path / "run.jsonl"
    report = ExecutionReport(goal="(on coffee_can_1 counter_1)", scene="grocery", seed=3)
    report.save(path)
    report.add_action(ActionRecord.from_outcome(0, report.goal, _outcome("FindObj")))
    lines = path.read_text().splitlines()
    assert [json.loads(line)["type"] for line in lines] == ["header", "action"]
    assert json.loads(lines[1])["action"] == "FindObj(robot_1, coffee_can_1, display_1)"


def test_a_finished_report_loads_back_equal(tmp_path):
    path = tmp_path / "run.jsonl"
    report = ExecutionReport(goal="(on coffee_can_1 counter_1)", scene="grocery", seed=3)
    report.save(path)
    failed = ActionRecord.from_outcome(0, report.goal, _outcome("PickObject", False, Cause.BLOCKED_BY))
    report.add_action(failed)
    report.add_failure(FailureRecord(0, report.goal, failed.action, failed.cause, failed.objects, "", replan=0))
    report.add_replan({"after_action": 0, "cause": "BLOCKED_BY"})
    report.add_time("motion", 0.25)
    report.finish(success=True, status="SUCCESS", final_state={"on_physical": [["coffee_can_1", "counter_1"]]})

    loaded = ExecutionReport.load(path)
    assert loaded.success and loaded.status == "SUCCESS"
    assert loaded.actions == report.actions
    assert loaded.failures[0].cause == "BLOCKED_BY" and loaded.failures[0].objects == ["cookie_box_2"]
    assert loaded.replans == [{"after_action": 0, "cause": "BLOCKED_BY"}]
    assert loaded.timings["motion"] == 0.25
    assert loaded.final_state == {"on_physical": [["coffee_can_1", "counter_1"]]}


def test_an_interrupted_run_loads_as_interrupted_with_its_actions(tmp_path):
    path = tmp_path / "run.jsonl"
    report = ExecutionReport(goal="(on coffee_can_1 counter_1)", scene="grocery")
    report.save(path)
    report.add_action(ActionRecord.from_outcome(0, report.goal, _outcome("MoveBase")))
    with path.open("a") as sink:
        sink.write('{"type": "action", "index": 1, "go')  # the process died mid-line
    loaded = ExecutionReport.load(path)
    assert loaded.status == "INTERRUPTED"
    assert [a.name for a in loaded.actions] == ["MoveBase"]


def test_the_summary_names_each_goal_its_status_and_the_time_per_component():
    report = ExecutionReport(goal="(on coffee_can_1 counter_1)")
    report.add_goal({"formula": "(on coffee_can_1 counter_1)", "kind": "order", "priority": 10,
                     "status": "GAVE_UP", "reason": "coffee_can_1 not found at display_1, storage_1"})
    report.add_time("task", 0.5)
    text = report.summary_text()
    assert "goal (on coffee_can_1 counter_1) (order, priority 10): GAVE_UP - coffee_can_1 not found at display_1, storage_1" in text
    assert "task 0.50s" in text
