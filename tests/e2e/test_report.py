"""The execution report: live JSON Lines, read back, torn last line tolerated."""

from __future__ import annotations

import json

import pytest

from core.errors import ReportError
from knowplan.report import ActionRecord, ExecutionReport, FailureRecord, ReportWarning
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
    with pytest.warns(ReportWarning, match="skipped 1 bad line.* line 3: not JSON"):
        loaded = ExecutionReport.load(path)
    assert loaded.status == "INTERRUPTED"
    assert [a.name for a in loaded.actions] == ["MoveBase"]
    assert loaded.skipped_lines == [3] and "skipped_lines" not in loaded.to_dict()
    with pytest.raises(ReportError, match=f"report {path}: line 3: not JSON"):
        ExecutionReport.load(path, strict=True)


def test_the_summary_names_each_goal_its_status_and_the_time_per_component():
    report = ExecutionReport(goal="(on coffee_can_1 counter_1)")
    report.add_goal({"formula": "(on coffee_can_1 counter_1)", "kind": "order", "priority": 10,
                     "status": "GAVE_UP", "reason": "coffee_can_1 not found at display_1, storage_1"})
    report.add_time("task", 0.5)
    text = report.summary_text()
    assert "goal (on coffee_can_1 counter_1) (order, priority 10): GAVE_UP - coffee_can_1 not found at display_1, storage_1" in text
    assert "task 0.50s" in text


def _goal(formula: str, kind: str, status: str, requested: bool, reason: str = "") -> dict:
    return {"formula": formula, "kind": kind, "priority": 10 if requested else 1, "requested": requested,
            "status": status, "reason": reason}


def test_restocking_not_requested_is_an_outcome_of_its_own(tmp_path):
    path = tmp_path / "run.jsonl"
    report = ExecutionReport(goal="(on coffee_can_1 counter_1)")
    report.save(path)
    report.add_goal(_goal("(on coffee_can_1 counter_1)", "order", "ACHIEVED", True))
    report.add_goal(_goal("(on soda_can_1 display_1)", "replenish", "GAVE_UP", False, "soda_can_1 not found at storage_1"))
    report.finish(success=True, status="SUCCESS")

    assert report.success and not report.all_achieved
    assert report.extra_outcome() == {"status": "FAILED", "achieved": [], "not_achieved": [
        {"formula": "(on soda_can_1 display_1)", "status": "GAVE_UP", "reason": "soda_can_1 not found at storage_1"}]}
    summary = json.loads(path.read_text().splitlines()[-1])
    assert summary["requested"] == {"status": "SUCCESS", "achieved": ["(on coffee_can_1 counter_1)"], "not_achieved": []}
    assert summary["extra"]["status"] == "FAILED"
    lines = report.summary_text().splitlines()
    assert lines[1] == "status: SUCCESS"
    restocking = lines.index("restocking (not requested): FAILED - 0 of 1 goals achieved")
    assert lines[restocking + 1].startswith("  goal (on soda_can_1 display_1) (replenish, priority 1): GAVE_UP")
    loaded = ExecutionReport.load(path)
    assert loaded.success and loaded.extra_outcome() == report.extra_outcome()


def test_a_run_without_restocking_has_no_extra_outcome_and_no_restocking_line():
    report = ExecutionReport(goal="(on coffee_can_1 counter_1)")
    report.add_goal({"formula": "(on coffee_can_1 counter_1)", "kind": "order", "priority": 10, "status": "ACHIEVED"})
    report.finish(success=True, status="SUCCESS")
    assert report.extra_outcome()["status"] == "NONE" and report.all_achieved
    assert report.requested_goals == report.goals  # records without the flag (older files) count as requested
    assert "restocking" not in report.summary_text()
