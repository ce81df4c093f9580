"""Report files read back: every intact record of a damaged file is kept, bad
lines are skipped and named, a file that is no report is a ReportError naming it; and a
report that cannot be written fails before the run, or once, cleanly, in the middle."""

from __future__ import annotations

import json
import os
import warnings
from dataclasses import MISSING, asdict, dataclass, field, fields
from pathlib import Path
from typing import get_type_hints

import pytest

from core.errors import ReportError
from knowplan.report import (
    ActionRecord,
    ExecutionReport,
    FailureRecord,
    ReportWarning,
    check_report_path,
    check_snapshot_dir,
)
from knowplan.report.files import MAX_LINE_BYTES
from knowplan.report.records import (
    GOAL_STATUSES, RUN_STATUSES, ActionLine, BadRecord, FailureLine, line_model, parse_record,
)
from planners.actions import Action, Cause, Outcome
from planners.goals import GoalStatus

GOAL = "(on coffee_can_1 counter_1)"


def _outcome(name: str, success: bool = True, cause: Cause | None = None) -> Outcome:
    action = Action(name, ("robot_1", "coffee_can_1", "display_1"), f"I am doing {name}")
    return Outcome(action, success, cause=cause, objects=("cookie_box_2",) if cause else (),
                   motions=[{"kind": "approach", "status": "SOLVED", "checks": 12}], timings={"motion": 0.1})


def _finished_report(path: Path, actions: int = 5) -> ExecutionReport:
    """A SUCCESS report of ``actions`` actions saved at ``path``: header, actions, goal, summary."""
    report = ExecutionReport(goal=GOAL, scene="grocery", seed=7)
    report.save(path)
    for index in range(actions):
        report.add_action(ActionRecord.from_outcome(index, GOAL, _outcome(f"Step{index}")))
    report.add_goal({"formula": GOAL, "name": "", "kind": "order", "priority": 10, "requested": True,
                     "status": "ACHIEVED", "reason": "", "replans": 0, "preempted": 0, "actions": []})
    report.finish(success=True, status="SUCCESS", final_state={"on_physical": [["coffee_can_1", "counter_1"]]})
    return report


def _replace_line(path: Path, number: int, text: str) -> None:
    lines = path.read_text().splitlines()
    lines[number - 1] = text
    path.write_text("\n".join(lines) + "\n")


def _load_warned(path: Path) -> tuple[ExecutionReport, str]:
    with pytest.warns(ReportWarning) as caught:
        report = ExecutionReport.load(path)
    return report, " ".join(str(w.message) for w in caught)


# -- damaged files keep their intact records --------------------------------------------
def test_a_corrupt_third_line_skips_only_that_line_and_keeps_the_summary_status(tmp_path):
    path = tmp_path / "run.jsonl"
    saved = _finished_report(path)
    _replace_line(path, 3, '{"type": "action", "index": 1, "go\x00l": garbage')  # line 3 is the 2nd action
    loaded, warning = _load_warned(path)
    assert loaded.status == "SUCCESS" and loaded.success
    assert loaded.skipped_lines == [3]
    assert "line 3" in warning and str(path) in warning
    assert [a.index for a in loaded.actions] == [0, 2, 3, 4]
    assert loaded.actions == [a for a in saved.actions if a.index != 1]
    assert loaded.goals == saved.goals and loaded.goal == GOAL and loaded.seed == 7


def test_a_corrupt_third_line_of_a_five_action_success_report_keeps_all_five_actions(tmp_path):
    path = tmp_path / "run.jsonl"
    report = ExecutionReport(goal=GOAL, scene="grocery", seed=7)
    report.save(path)
    failed = ActionRecord.from_outcome(0, GOAL, _outcome("PickObject", False, Cause.BLOCKED_BY))
    report.add_action(failed)
    report.add_failure(FailureRecord(0, GOAL, failed.action, failed.cause, failed.objects, "", replan=0))  # line 3
    for index in range(1, 5):
        report.add_action(ActionRecord.from_outcome(index, GOAL, _outcome(f"Step{index}")))
    report.finish(success=True, status="SUCCESS")
    _replace_line(path, 3, "#!corrupt")
    loaded, warning = _load_warned(path)
    assert loaded.actions == report.actions and len(loaded.actions) == 5
    assert loaded.status == "SUCCESS" and loaded.skipped_lines == [3] and "line 3" in warning
    assert loaded.failures == []


def test_a_utf8_bom_is_accepted(tmp_path):
    path = tmp_path / "run.jsonl"
    saved = _finished_report(path)
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # nothing skipped, nothing warned
        loaded = ExecutionReport.load(path)
    assert loaded.goal == GOAL and loaded.actions == saved.actions and loaded.status == "SUCCESS"
    assert loaded.skipped_lines == []


def test_a_torn_summary_loads_every_earlier_record_as_interrupted(tmp_path):
    path = tmp_path / "run.jsonl"
    saved = _finished_report(path)
    text = path.read_text()
    path.write_text(text[: text.rindex('"status"')])  # the process died writing the summary
    loaded, warning = _load_warned(path)
    assert loaded.status == "INTERRUPTED" and not loaded.success
    assert loaded.actions == saved.actions and loaded.goals == saved.goals
    assert loaded.skipped_lines == [8] and "line 8" in warning


def test_windows_line_ends_and_blank_lines_are_no_bad_lines(tmp_path):
    path = tmp_path / "run.jsonl"
    saved = _finished_report(path)
    path.write_bytes(path.read_bytes().replace(b"\n", b"\r\n\r\n"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        loaded = ExecutionReport.load(path)
    assert loaded.actions == saved.actions and loaded.status == "SUCCESS"


# -- files that are no report ------------------------------------------------------------
def _no_report(path: Path, match: str) -> None:
    for strict in (False, True):
        with pytest.raises(ReportError, match=match) as raised:
            ExecutionReport.load(path, strict=strict)
        assert str(path) in str(raised.value)


def test_an_empty_file_is_a_report_error(tmp_path):
    path = tmp_path / "run.jsonl"
    path.write_text("")
    _no_report(path, "empty file")
    path.write_text("\n  \n")
    _no_report(path, "empty file")


def test_a_binary_file_is_a_report_error_naming_it(tmp_path):
    path = tmp_path / "picture.png"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe" + bytes(range(256)))
    _no_report(path, r"not a knowplan execution report: no valid record in 4 lines \(line 1: not UTF-8")


def test_a_directory_and_a_missing_file_are_report_errors(tmp_path):
    _no_report(tmp_path, "is a directory")
    _no_report(tmp_path / "absent.jsonl", "no such file")


def test_prose_and_other_json_are_no_report(tmp_path):
    prose = tmp_path / "notes.txt"
    prose.write_text("Shopping list:\nmilk\ncoffee\n")
    _no_report(prose, r"not a knowplan execution report: no valid record in 3 lines \(line 1: not JSON")
    other = tmp_path / "config.json"
    other.write_text('{"a": 1}\n')
    _no_report(other, r"no valid record in 1 lines \(line 1: no \"type\"")


# -- bad lines: skipped, or with strict a ReportError naming the line ---------------------
def _valid_action_line(**changes) -> str:
    record = {"type": "action", **ActionRecord.from_outcome(9, GOAL, _outcome("Extra")).__dict__, **changes}
    return json.dumps(record)


BAD_LINES = {
    "a JSON list": ('["action", 1]', "got a JSON list"),
    "a number": ("42", "got a JSON number"),
    "an unknown field": (_valid_action_line(colour="red"), "colour: Extra inputs are not permitted"),
    "an unknown type": ('{"type": "checkpoint", "at": 3}', "unknown type 'checkpoint'"),
    "a string for a bool": (_valid_action_line(success="yes"), "success: Input should be a valid boolean"),
    "a header without keys": ('{"type": "header"}', "header record: goal: Field required"),
    "a bad summary status": ('{"type": "summary", "success": true, "status": "GREAT", "message": ""}',
                             "status: Input should be"),
    "nesting 100,000 deep": ('{"type": "replan", "x": ' + "[" * 100_000 + "]" * 100_000 + "}",
                             "nested too deeply"),
}


@pytest.mark.parametrize("what", sorted(BAD_LINES))
def test_a_bad_line_is_skipped_and_strict_names_it(tmp_path, what):
    line, why = BAD_LINES[what]
    path = tmp_path / "run.jsonl"
    saved = _finished_report(path)
    _replace_line(path, 4, line)  # the 3rd action
    loaded, warning = _load_warned(path)
    assert loaded.skipped_lines == [4] and why in warning
    assert loaded.actions == [a for a in saved.actions if a.index != 2] and loaded.status == "SUCCESS"
    with pytest.raises(ReportError, match=f"report {path}: line 4: .*{why[:20]}"):
        ExecutionReport.load(path, strict=True)


def test_a_line_longer_than_the_limit_is_skipped_unread(tmp_path):
    path = tmp_path / "run.jsonl"
    saved = _finished_report(path)
    _replace_line(path, 2, '{"type": "replan", "x": "' + "y" * MAX_LINE_BYTES + '"}')
    loaded, warning = _load_warned(path)
    assert loaded.skipped_lines == [2] and f"longer than {MAX_LINE_BYTES} bytes" in warning
    assert len(loaded.actions) == len(saved.actions) - 1 and loaded.status == "SUCCESS"


def test_goal_records_of_older_files_without_requested_count_as_requested(tmp_path):
    path = tmp_path / "run.jsonl"
    path.write_text("\n".join(json.dumps(r) for r in [
        {"type": "header", "goal": GOAL, "scene": "grocery", "seed": 0},
        {"type": "goal", "formula": GOAL, "kind": "order", "priority": 10, "status": "ACHIEVED"},
        {"type": "summary", "success": True, "status": "SUCCESS", "message": "", "timings": {"kb": 1},
         "final_state": {}},
    ]) + "\n")
    loaded = ExecutionReport.load(path, strict=True)
    assert loaded.requested_goals == loaded.goals == [
        {"formula": GOAL, "kind": "order", "priority": 10, "status": "ACHIEVED"}]
    assert loaded.timings == {"kb": 1.0}


def test_the_line_models_match_the_records_and_the_statuses_the_engine_writes():
    assert list(ActionLine.model_fields) == [f.name for f in fields(ActionRecord)]
    assert list(FailureLine.model_fields) == [f.name for f in fields(FailureRecord)]
    assert set(GoalStatus.__members__) <= set(GOAL_STATUSES) & set(RUN_STATUSES)


@pytest.mark.parametrize("record, model, loosened", [(ActionRecord, ActionLine, {"timings"}),
                                                     (FailureRecord, FailureLine, set())])
def test_each_line_model_field_has_its_records_type_and_default(record, model, loosened):
    hints = get_type_hints(record)
    for item in fields(record):
        line_field = model.model_fields[item.name]
        if item.name not in loosened:  # timings: a NaN is written as null, so a line may hold None
            assert line_field.annotation == hints[item.name], item.name
        required = item.default is MISSING and item.default_factory is MISSING
        assert line_field.is_required() == required, item.name
        if not required:
            default = item.default if item.default is not MISSING else item.default_factory()
            assert line_field.get_default(call_default_factory=True) == default, item.name


def test_a_field_added_to_a_record_is_checked_and_read_back_with_its_default():
    @dataclass
    class Probe:
        index: int
        tags: list[str] = field(default_factory=list)

    Line = line_model(Probe)
    assert Line.model_validate({"index": 1}).model_dump() == asdict(Probe(1))
    assert Line.model_validate({"index": 1, "tags": ["a"]}).model_dump() == asdict(Probe(1, ["a"]))
    for bad in ({"index": "1"}, {"index": 1, "colour": "red"}, {"tags": []}):  # strict, no extra, required
        with pytest.raises(ValueError):
            Line.model_validate(bad)


def test_an_action_line_is_written_exactly_as_before(tmp_path):
    report = ExecutionReport(goal=GOAL, scene="grocery", seed=3)
    report.save(tmp_path / "run.jsonl")
    record = ActionRecord.from_outcome(0, GOAL, _outcome("PickObject", False, Cause.BLOCKED_BY))
    report.add_action(record)
    report.close()
    line = (tmp_path / "run.jsonl").read_text().splitlines()[1]
    assert line == (
        '{"type": "action", "index": 0, "goal": "(on coffee_can_1 counter_1)", '
        '"action": "PickObject(robot_1, coffee_can_1, display_1)", "name": "PickObject", '
        '"args": ["robot_1", "coffee_can_1", "display_1"], "annotation": "I am doing PickObject", '
        '"success": false, "cause": "BLOCKED_BY", "objects": ["cookie_box_2"], "message": "", "tries": 0, '
        '"checks": 0, "motions": [{"kind": "approach", "status": "SOLVED", "checks": 12}], '
        '"timings": {"motion": 0.1}}')
    assert ActionRecord(**parse_record(json.loads(line))[1]) == record
    with pytest.raises(BadRecord, match="tries"):
        parse_record({**json.loads(line), "tries": "0"})


# -- round trip ---------------------------------------------------------------------------
def test_load_of_save_gives_equal_records(tmp_path):
    report = ExecutionReport(goal=GOAL, scene="grocery", seed=3)
    failed = ActionRecord.from_outcome(0, GOAL, _outcome("PickObject", False, Cause.BLOCKED_BY))
    report.add_action(failed)
    report.add_failure(FailureRecord(0, GOAL, failed.action, failed.cause, failed.objects, "blocked", replan=0))
    report.add_replan({"after_action": 0, "goal": GOAL, "cause": "BLOCKED_BY", "objects": ["cookie_box_2"]})
    report.add_action(ActionRecord.from_outcome(1, GOAL, _outcome("PickObject")))
    report.add_goal({"formula": GOAL, "kind": "order", "priority": 10, "requested": True, "status": "ACHIEVED",
                     "reason": "", "replans": 1, "preempted": 0, "actions": [failed.action]})
    report.add_time("motion", 0.5)
    report.finish(success=True, status="SUCCESS", final_state={"holding": []})
    loaded = ExecutionReport.load(report.save(tmp_path / "run.jsonl"), strict=True)
    assert loaded == report  # header, actions, failures, replans, goals, status, timings, state
    assert (loaded.actions, loaded.failures, loaded.replans, loaded.goals, loaded.status) == (
        report.actions, report.failures, report.replans, report.goals, report.status)


# -- writing --------------------------------------------------------------------------------
def test_check_report_path_names_a_path_that_cannot_be_written(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    with pytest.raises(ReportError, match=f"report path {blocker}/run.jsonl: {blocker} is a file"):
        check_report_path(blocker / "run.jsonl")
    with pytest.raises(ReportError, match=f"report path {blocker}/deeper/run.jsonl: {blocker} is a file"):
        check_report_path(blocker / "deeper" / "run.jsonl")
    with pytest.raises(ReportError, match=f"report path {tmp_path}: is a directory"):
        check_report_path(tmp_path)
    with pytest.raises(ReportError, match="report path /dev/full: cannot write there: No space left"):
        check_report_path("/dev/full")
    if os.geteuid() != 0:  # root writes through any permission bits; the cases above stand
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        with pytest.raises(ReportError, match=f"report path {locked}/run.jsonl: cannot write there"):
            check_report_path(locked / "run.jsonl")


def test_check_report_path_leaves_nothing_behind_and_an_existing_file_unchanged(tmp_path):
    assert check_report_path(tmp_path / "new.jsonl") == tmp_path / "new.jsonl"
    assert not (tmp_path / "new.jsonl").exists()
    assert check_report_path(tmp_path / "sub" / "new.jsonl") == tmp_path / "sub" / "new.jsonl"
    assert not (tmp_path / "sub").exists()
    (tmp_path / "old.jsonl").write_text("kept\n")
    check_report_path(tmp_path / "old.jsonl")
    assert (tmp_path / "old.jsonl").read_text() == "kept\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.jsonl"]


def test_check_snapshot_dir_creates_the_folder_and_refuses_a_file(tmp_path):
    assert check_snapshot_dir(tmp_path / "shots" / "run1") == tmp_path / "shots" / "run1"
    assert (tmp_path / "shots" / "run1").is_dir() and list((tmp_path / "shots" / "run1").iterdir()) == []
    picture = tmp_path / "picture.png"
    picture.write_bytes(b"png")
    with pytest.raises(ReportError, match=f"snapshots folder {picture}: is a file"):
        check_snapshot_dir(picture)
    with pytest.raises(ReportError, match=f"snapshots folder {picture}/run1: {picture} is a file"):
        check_snapshot_dir(picture / "run1")


def test_save_to_a_path_that_cannot_be_written_is_a_report_error(tmp_path):
    report = ExecutionReport(goal=GOAL)
    with pytest.raises(ReportError, match="report path /dev/full: cannot write there"):
        report.save("/dev/full")
    with pytest.raises(ReportError, match=f"report path {tmp_path}: is a directory"):
        report.save(tmp_path)


def test_a_write_failing_mid_run_raises_once_and_keeps_the_records(tmp_path):
    path = tmp_path / "run.jsonl"
    report = ExecutionReport(goal=GOAL, scene="grocery")
    report.save(path)
    report.add_action(ActionRecord.from_outcome(0, GOAL, _outcome("MoveBase")))
    report._sink.close()
    report._sink = open("/dev/full", "w", encoding="utf-8")  # a real file whose every write fails: disk full
    with pytest.raises(ReportError, match=f"could not write the report to {path}: No space left on device"):
        report.add_action(ActionRecord.from_outcome(1, GOAL, _outcome("FindObj")))
    assert report.write_error is not None and str(path) in str(report.write_error)
    report.add_goal({"formula": GOAL, "kind": "order", "priority": 10, "status": "ABORTED"})  # the abort path
    report.finish(success=False, status="ABORTED", message="ReportError: disk full")  # does not raise
    report.close()
    assert [a.name for a in report.actions] == ["MoveBase", "FindObj"] and report.status == "ABORTED"
    assert len(report.goals) == 1
    written = ExecutionReport.load(path, strict=True)  # what was written before stays intact
    assert [a.name for a in written.actions] == ["MoveBase"] and written.status == "INTERRUPTED"


def test_an_engine_with_an_unwritable_report_fails_before_the_first_action(engine_factory):
    actions: list[ActionRecord] = []
    with pytest.raises(ReportError, match="report path /dev/full"):  # from Engine() or, at the latest, run()
        engine = engine_factory("grocery", report_path="/dev/full", on_action=actions.append)
        engine.post_goal(GOAL)
        engine.run()
    assert actions == []
