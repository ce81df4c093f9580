"""The Engine's run in steps (``start_run``, ``note_requested``, ``serve_queue``, ``finish_run``,
``abort_run``): what ``knowplan.commands`` serves a spoken command with, tested directly on the
real engine. The goals are contradictory, so they fail UNSOLVABLE before any action (seconds)."""

from __future__ import annotations

import pytest

from knowplan.engine import Engine
from knowplan.report import ExecutionReport

NEVER = "(and (on coffee_can_1 counter_1) (on coffee_can_1 display_1))"  # no state satisfies it


@pytest.fixture(scope="module")
def engine(tmp_path_factory):
    with Engine("grocery", report_path=tmp_path_factory.mktemp("run") / "run.jsonl") as built:
        yield built


def _on_disk(engine: Engine) -> ExecutionReport:
    return ExecutionReport.load(engine.report_path, strict=True)


def test_a_started_run_is_on_disk_at_once_and_finishing_it_writes_the_summary(engine):
    report = engine.start_run("bring me a can")
    assert report is engine.report and report.status == "RUNNING" and report.goal == "bring me a can"
    before = _on_disk(engine)
    assert before.goal == "bring me a can" and before.status == "INTERRUPTED"  # no summary yet
    assert engine.finish_run("SUCCESS") is engine.report
    after = _on_disk(engine)
    assert (after.goal, after.status, after.success, after.message) == ("bring me a can", "SUCCESS", True, "")
    assert after.final_state, "the KB's final state is in the summary"


def test_a_run_finished_with_another_status_failed_and_says_why(engine):
    engine.start_run("hum a tune")
    engine.finish_run("UNRESOLVED", "not a task")
    loaded = _on_disk(engine)
    assert (loaded.status, loaded.success, loaded.message) == ("UNRESOLVED", False, "not a task")


def test_serve_queue_records_each_served_goal_into_the_open_report(engine):
    goal = engine.manager.post_goal(NEVER)
    engine.start_run("t")
    goal_reports, status, message = engine.serve_queue(until_idle=False)
    assert (status, message) == ("SUCCESS", "")  # the queue was served; the goal's own outcome is its report's
    assert [r.goal.seq for r in goal_reports] == [goal.seq] and not goal_reports[0].success
    [record] = engine.report.goals
    assert record["formula"] == NEVER and record["status"] == "FAILED" and "UNSOLVABLE" in record["reason"]
    engine.finish_run("FAILED", record["reason"])
    assert _on_disk(engine).goals == engine.report.goals


@pytest.mark.parametrize("noted", [False, True])
def test_a_noted_goal_is_the_users_and_titles_the_next_run(engine, noted):
    goal = engine.manager.post_goal(NEVER, kind="replenish")  # a kind the manager posts on its own
    if noted:
        engine.note_requested(goal)
    report = engine.run(until_idle=False)
    [record] = report.goals
    assert record["requested"] is noted
    assert report.goal == (NEVER if noted else "")
    assert report.success is not noted  # only a requested goal that failed fails the run
    assert engine.run(until_idle=False).goal == "", "start_run forgot the goals noted before"


def test_abort_run_records_the_finished_goals_and_names_the_error(engine):
    engine.manager.post_goal(NEVER)
    finished = engine.manager.run(until_idle=False)  # served outside a run: not recorded yet
    engine.start_run("t")
    assert engine.abort_run(RuntimeError("the arm is gone"), finished) is engine.report
    loaded = _on_disk(engine)
    assert (loaded.status, loaded.success, loaded.message) == ("ABORTED", False, "RuntimeError: the arm is gone")
    assert [g["formula"] for g in loaded.goals] == [NEVER]


def test_abort_run_of_an_interrupt_is_interrupted(engine):
    engine.start_run("t")
    engine.abort_run(KeyboardInterrupt())
    loaded = _on_disk(engine)
    assert (loaded.status, loaded.message, loaded.goals) == ("INTERRUPTED", "interrupted by the user", [])


def test_an_error_while_serving_closes_the_report_and_propagates(engine_factory, tmp_path):
    engine = engine_factory("grocery", report_path=tmp_path / "run.jsonl")
    engine.post_goal("(on coffee_can_1 counter_1)")

    def fail(action):
        raise RuntimeError(f"no power for {action.name}")

    engine.before_action_hooks.append(fail)
    engine.start_run("t")
    with pytest.raises(RuntimeError, match="no power"):
        engine.serve_queue(until_idle=False)
    loaded = _on_disk(engine)
    assert loaded.status == "ABORTED" and loaded.message.startswith("RuntimeError: no power for ")
    [record] = loaded.goals
    assert record["formula"] == "(on coffee_can_1 counter_1)" and record["status"] == "ABORTED"
