"""Bad options and goals fail up front, naming the option and what was expected.

An Engine option is checked before the scene is even loaded: each case below passes a
scene that does not exist, so getting the option's error (not a SceneError) shows the
world was never built. The goal cases share one real Engine on the grocery scene.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys

import pytest

from core.errors import BackendError, DomainError, FaultConfigError, KnowplanError, OptionError, ReportError
from core.paths import REPO_ROOT
from knowplan.cli import main
from knowplan.engine import Engine
from tmi.params import TmiParams

NO_SCENE = "no_such_scene_for_option_tests"
ORDER = "(on coffee_can_1 counter_1)"


@pytest.mark.parametrize(("options", "error", "message"), [
    ({"seed": -1}, OptionError, r"seed: expected an integer in 0\.\.2\*\*32-1, got -1"),
    ({"seed": "abc"}, OptionError, r"seed: expected an integer .*got 'abc'"),
    ({"seed": None}, OptionError, "seed: expected an integer"),
    ({"seed": 1.7}, OptionError, "seed: expected an integer .*got 1.7"),
    ({"seed": True}, OptionError, "seed: expected an integer"),
    ({"seed": 2**32}, OptionError, "seed: expected an integer"),
    ({"planner": 123}, OptionError, "planner: expected one of .*fast-downward.*got int 123"),
    ({"planner": "fastest"}, BackendError, "planner: unknown 'fastest'; expected one of .*pyperplan"),
    ({"motion": None}, OptionError, "motion: expected one of .*RRTConnect.*got NoneType"),
    ({"motion": "RRTFastest"}, BackendError, "motion: unknown 'RRTFastest'; expected one of .*RRTConnect"),
    ({"mode": "fast"}, OptionError, "mode: unknown 'fast'; expected one of offline, online"),
    ({"gui": "yes"}, OptionError, "gui: expected True or False"),
    ({"on_action": 3}, OptionError, "on_action: expected a function"),
    ({"faults": {"grasp_slip_probability": "often"}}, FaultConfigError,
     r"grasp_slip_probability: expected a probability in \[0, 1\], got 'often'"),
    ({"faults": {"grasp_slip_probability": 7.5}}, FaultConfigError, "grasp_slip_probability: .*got 7.5"),
    ({"faults": {"pose_noise_m": math.nan}}, FaultConfigError, "pose_noise_m: expected a finite non-negative"),
    ({"faults": {"slip_probability": 0.5}}, FaultConfigError, "unknown fields 'slip_probability'; known: grasp_slip"),
    ({"faults": [0.5]}, FaultConfigError, "faults: expected a FaultConfig or a dict"),
    ({"tmi_params": {"max_checks_per_action": -1}}, OptionError, "max_checks_per_action: expected non-negative"),
    ({"tmi_params": {"max_checks_per_query": 0}}, OptionError, "max_checks_per_query: expected an integer >= 1"),
    ({"tmi_params": {"safety_time_s_per_action": 0}}, OptionError, "safety_time_s_per_action: expected a number > 0"),
    ({"tmi_params": {"time_limit_per_action": 5}}, OptionError,
     r"unknown TMI parameters \['time_limit_per_action'\]; known: .*max_checks_per_action"),
    ({"tmi_params": 5}, OptionError, "tmi_params: expected a TmiParams, a dict"),
])
def test_a_bad_engine_option_fails_before_the_scene_is_loaded(options, error, message):
    with pytest.raises(error, match=message):
        Engine(NO_SCENE, **options)


def test_a_scene_that_is_not_a_name_path_or_scene_is_refused():
    with pytest.raises(OptionError, match="scene: expected a scene name.*got int 123"):
        Engine(123)


def test_bad_report_and_snapshot_paths_fail_before_the_scene_is_loaded(tmp_path):
    a_file = tmp_path / "notes.txt"
    a_file.write_text("x")
    with pytest.raises(ReportError, match="is a directory; expected a file path"):
        Engine(NO_SCENE, report_path=tmp_path)
    with pytest.raises(ReportError, match="notes.txt is a file, not a folder"):
        Engine(NO_SCENE, report_path=a_file / "run.jsonl")
    with pytest.raises(ReportError, match="snapshots folder .*notes.txt: is a file, not a folder"):
        Engine(NO_SCENE, snapshots=a_file)
    with pytest.raises(OptionError, match="report_path: expected a file path"):
        Engine(NO_SCENE, report_path=42)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]  # the checks wrote nothing


def test_tmi_budgets_of_zero_are_refused_naming_the_field():
    for name in ("max_yaw_tries", "min_checks_per_query", "base_max_checks_per_query", "look_frames"):
        with pytest.raises(OptionError, match=f"TmiParams.{name}: expected an integer >= 1"):
            TmiParams(**{name: 0})
    with pytest.raises(OptionError, match="max_checks_per_query: expected an integer, got 2.5"):
        TmiParams(max_checks_per_query=2.5)


# -- goals on a real Engine ---------------------------------------------------------------

@pytest.fixture(scope="module")
def grocery():
    with Engine("grocery") as engine:
        yield engine


@pytest.mark.parametrize(("goal", "message"), [
    (123, "goal: expected a PDDL formula string .*got int 123"),
    (None, "goal: expected a PDDL formula string"),
    (b"(on coffee_can_1 counter_1)", "got bytes"),
    ("  ", "goal: expected a PDDL formula"),
    ("(and " * 5000 + ORDER + ")" * 5000, "nested deeper than 100"),
    ("(on counter_1 display_1)", r"\(on counter_1 display_1\): argument 1 of on must be an item, counter_1 is a place"),
    ("(holding robot_1)", "argument 1 of holding must be an item, robot_1 is a robot"),
    (ORDER[:-1] + " \udc80)", "not valid text"),
    ("(and " + ORDER * 60_000 + ")", "characters long; expected at most"),
])
def test_a_bad_goal_is_refused_when_posted_and_nothing_is_queued(grocery, goal, message):
    queued = list(grocery.manager.queue)
    with pytest.raises(DomainError, match=message):
        grocery.post_goal(goal)
    assert grocery.manager.queue == queued


@pytest.mark.parametrize("priority", [math.nan, math.inf, -1, True, "high", "10", 2.5])
def test_a_bad_priority_is_refused_naming_priority(grocery, priority):
    queued = list(grocery.manager.queue)
    with pytest.raises(OptionError, match="priority: expected a non-negative integer"):
        grocery.post_goal(ORDER, priority)
    with pytest.raises(OptionError, match="priority: expected a non-negative integer"):
        grocery.order("CoffeeCan", priority=priority)
    assert grocery.manager.queue == queued


def test_integer_priorities_are_kept(grocery):
    goal = grocery.post_goal(ORDER, 0)
    try:
        assert goal.priority == 0
    finally:
        grocery.manager.queue.clear()
        grocery._posted.clear()


def test_a_contradictory_goal_fails_before_any_action_runs(grocery):
    grocery.post_goal("(and (on coffee_can_1 counter_1) (on coffee_can_1 display_1))")
    report = grocery.run(until_idle=False)
    assert report.actions == []
    assert not report.success
    [goal] = report.goals
    assert goal["status"] == "FAILED" and "UNSOLVABLE" in goal["reason"], goal
    assert "contradictory goal" in goal["reason"] and "coffee_can_1" in goal["reason"], goal


# -- the CLI --------------------------------------------------------------------------------

@pytest.mark.parametrize(("argv", "message"), [
    (["plan", "grocery", ORDER, "--seed", "-1"], r"OptionError: --seed: expected an integer in 0\.\.2\*\*32-1, got -1"),
    (["plan", "grocery", ORDER, "--seed", "abc"], "OptionError: --seed: expected an integer .*got 'abc'"),
    (["plan", "grocery", ORDER, "--planner", "fastest"], "BackendError: planner: unknown 'fastest'"),
    (["bench", "../x"], "BackendError: bench: unknown benchmark '../x'; expected one of: .*motion"),
    (["bench", "/tmp/x.py"], "BackendError: bench: unknown benchmark '/tmp/x.py'"),
    (["bench", "benchmarks/motion"], "BackendError: bench: unknown benchmark 'benchmarks/motion'"),
    (["query", "grocery", "on_physical(X, display_1"], "QueryError: Query .*expected predicate"),
    (["plan", NO_SCENE, ORDER], f"SceneError: .*{NO_SCENE}"),
    (["plan", "grocery", ORDER, "--report", "."], "ReportError: report path .: is a directory"),
    (["plan", "grocery", ORDER, "--snapshots", "pyproject.toml"], "ReportError: snapshots folder pyproject.toml: is a file"),
])
def test_the_cli_prints_one_line_and_exits_2_on_bad_input(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    assert err.startswith("knowplan: ")
    assert re.search(message, err), err


@pytest.mark.parametrize(("argv", "named"), [
    (["query", "grocery", "--no-survey", os.fsdecode(b"on_physical(X, \xff)")], r"argument 4 b'on_physical\(X, \\xff\)'"),
    (["plan", "grocery", os.fsdecode(b"(on caf\xe9 counter_1)")], r"argument 3 b'\(on caf\\xe9 counter_1\)': .*0xe9 at offset 7 "),
    (["say", "grocery", os.fsdecode(b"bring me a \xff")], "argument 3 "),
    (["tab", "path", os.fsdecode(b"\xff")], "argument 3 "),
    (["plan", "grocery", ORDER, "--report", os.fsdecode(b"\xff.jsonl")], r"argument 5 b'\\xff.jsonl' \(after '--report'\)"),
    ([os.fsdecode(b"\xff")], "argument 1 "),  # before argparse: no usage text either
])
def test_an_argument_that_is_not_utf8_is_one_line_naming_it(capsys, argv, named):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert re.search(f"^knowplan: OptionError: {named}", err) and "expected UTF-8 text" in err, err


def test_the_real_command_line_with_an_invalid_byte_prints_one_line(tmp_path):
    for text in (b"please bring me a \xff", b"caf\xe9"):
        command = [sys.executable, "-m", "knowplan.cli", "say", "grocery", os.fsdecode(text)]
        done = subprocess.run(command, cwd=REPO_ROOT, capture_output=True, timeout=300,
                              env={**os.environ, "KNOWPLAN_TAB_DB": str(tmp_path / "tab.sqlite")})
        err = done.stderr.decode("utf-8", "replace")
        assert done.returncode == 2, err
        assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
        assert err.startswith("knowplan: OptionError: argument 3 ") and "expected UTF-8 text" in err, err
        assert done.stdout == b""


def test_a_bad_user_seed_is_named(capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))  # the default bank, seeded on first use
    monkeypatch.delenv("KNOWPLAN_TAB_DB", raising=False)
    assert main(["say", "grocery", "bring me a can", "--wants", "CoffeeCan", "--user-seed", "x"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("knowplan: OptionError: --user-seed: expected an integer") and "'x'" in err, err


def test_debug_prints_the_traceback_too(capsys):
    for argv in (["--debug", "plan", "grocery", ORDER, "--seed", "-1"], ["plan", "grocery", ORDER, "--seed", "-1", "--debug"]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert "Traceback" in err and err.strip().splitlines()[-1].startswith("knowplan: OptionError: --seed")


def test_every_error_class_used_here_is_a_knowplan_error():
    for error in (OptionError, DomainError, FaultConfigError, BackendError, ReportError):
        assert issubclass(error, KnowplanError)
