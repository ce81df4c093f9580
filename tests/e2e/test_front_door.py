"""The front door: bad input, the CLI, and interruptions."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import knowplan
from core.errors import BackendError, DomainError, QueryError, SceneError
from core.paths import REPO_ROOT
from knowplan.cli import main, parse_query
from knowplan.report import ExecutionReport


def test_an_unknown_scene_lists_the_available_ones():
    with pytest.raises(SceneError, match="grocery.*tabletop_clutter|tabletop_clutter.*grocery"):
        knowplan.Engine("supermarket_9")


def test_a_goal_naming_an_unknown_object_names_it_and_the_known_ones(engine_factory):
    engine = engine_factory("grocery")
    with pytest.raises(DomainError, match="caviar_1.*known.*coffee_can_1"):
        engine.post_goal("(on caviar_1 counter_1)")


def test_a_goal_naming_an_unknown_predicate_names_it(engine_factory):
    engine = engine_factory("grocery")
    with pytest.raises(DomainError, match="levitating"):
        engine.post_goal("(levitating coffee_can_1)")


def test_an_unknown_planner_lists_the_installed_ones():
    with pytest.raises(BackendError, match="fast-downward"):
        knowplan.Engine("grocery", planner="magic-planner")


def test_an_unknown_motion_planner_lists_the_known_ones():
    with pytest.raises(BackendError, match="RRTConnect"):
        knowplan.Engine("grocery", motion="TeleportPlanner")


def test_an_impossible_goal_ends_without_a_plan_instead_of_hanging():
    started = time.perf_counter()
    report = knowplan.plan_and_execute("(and (holding coffee_can_1) (holding tea_box_1))", scene="grocery")
    assert not report.success
    assert "plan" in (report.status + report.message).lower()
    assert report.actions == []
    assert time.perf_counter() - started < 60


def test_parse_query_never_builds_prolog_text():
    assert parse_query("on_physical(X, display_1)") == ("on_physical", ["X", "display_1"])
    assert parse_query("empty_hand(H)") == ("empty_hand", ["H"])
    with pytest.raises(QueryError, match="expected predicate"):
        parse_query("on_physical(X), halt")


def test_cli_query_answers_from_what_the_robot_perceived(capsys):
    assert main(["query", "grocery", "on_physical(X, display_1)"]) == 0
    answers = capsys.readouterr().out.splitlines()
    assert "X = coffee_can_1" in answers
    assert all(line.startswith("X = ") for line in answers)


def test_cli_query_with_an_injection_attempt_is_just_an_unknown_atom(capsys):
    assert main(["query", "grocery", "--no-survey", "on_physical(X, 'x'')' halt)"]) in (0, 2)
    assert "halt" not in capsys.readouterr().out


def test_cli_bench_lists_the_benchmarks_on_an_unknown_name(capsys):
    assert main(["bench", "no_such_benchmark"]) == 2
    assert "kb_queries" in capsys.readouterr().err


def test_sigint_leaves_a_valid_report_of_everything_up_to_the_interruption(tmp_path: Path):
    report_path = tmp_path / "run.jsonl"
    command = [sys.executable, "-m", "knowplan.cli", "plan", "grocery", "(on coffee_can_1 counter_1)",
               "--report", str(report_path)]
    # Ctrl-C at a shell: the CLI starts with SIGINT at its default. An ignored SIGINT is
    # inherited across exec (a test runner's worker may ignore it), and Python then installs
    # no KeyboardInterrupt: the run went on to the end and exited 0
    process = subprocess.Popen(command, cwd=REPO_ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               env={**os.environ, "PYTHONUNBUFFERED": "1"}, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    seen = []
    try:
        for line in process.stdout:  # progress lines: "[ 0] ok  I am moving ..."
            seen.append(line)
            if line.startswith("[ 1]"):
                break
        process.send_signal(signal.SIGINT)
        seen.append(process.stdout.read())
        process.wait(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 130, "".join(seen)[-3000:]  # what the run printed, to read a miss
    report = ExecutionReport.load(report_path)
    assert report.status == "INTERRUPTED"
    assert report.goal == "(on coffee_can_1 counter_1)"
    assert [a.name for a in report.actions][:2] == ["MoveBase", "FindObj"]
    assert all(a.success for a in report.actions[:2])


def test_cli_backends_lists_every_pluggable_part(capsys):
    assert main(["backends"]) == 0
    lines = dict(line.split(": ", 1) for line in capsys.readouterr().out.splitlines())
    assert {"fast-downward", "pyperplan"} <= set(lines["task planners"].split(", "))
    assert "RRTConnect" in lines["motion planners"].split(", ")
    assert lines["ontology loaders"] == "owlready2, rdflib"
