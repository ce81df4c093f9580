"""Spoken commands served end to end (seed 000 on the real engine): classified, retrieved from
the Test Action Bank, grounded in the KB, and acted on in grocery.yaml; an ambiguous command
is resolved by test actions shown to a seeded simulated user."""

from __future__ import annotations

import pytest

from knowplan import Engine
from knowplan.report import ExecutionReport
from tab.bank import TestActionBank
from tab.classify import classify
from tab.ground import ground
from tab.simulated_user import SimulatedUser


@pytest.fixture(scope="module")
def bank(tmp_path_factory):
    return TestActionBank(tmp_path_factory.mktemp("tab") / "tab.sqlite", init=True)


def _steps(result, kind):
    return [step for step in result.report.commands if step["step"] == kind]


def _on(engine, item):
    return [a["P"] for a in engine.kb.ask("on_physical", item, "P")]


def test_a_coffee_can_is_brought_to_the_counter(bank, tmp_path):
    with Engine("grocery", seed=0, report_path=tmp_path / "run.jsonl") as engine:
        result = engine.command("please bring me a coffee can", bank=bank)
        delivered = [i for i in engine.kb.individuals(cls="CoffeeCan") if engine.home in _on(engine, i)]
    assert result.success, result.reason
    assert result.classification.category == "pass"
    assert [s["step"] for s in result.report.commands][:4] == ["heard", "classified", "retrieved", "grounded"]
    assert _steps(result, "grounded")[0]["classes"] == ["CoffeeCan"]
    assert result.goal == f"(on {delivered[0]} {engine.home})" and len(delivered) == 1
    assert not _steps(result, "test_action"), "one class meant: no test actions needed"
    assert [a.name for a in result.report.actions][-1] == "ReleaseObject"
    loaded = ExecutionReport.load(tmp_path / "run.jsonl", strict=True)
    assert loaded.commands == result.report.commands and loaded.status == "SUCCESS"


def test_an_ambiguous_can_is_resolved_by_test_actions_and_the_user(bank):
    with Engine("grocery", seed=0) as engine:
        classes = list(dict.fromkeys(engine.kb.class_of(c.instance)
                                     for c in ground(classify("bring me a can"), engine.kb).candidates))
        assert len(classes) > 1, "the store has several kinds of can"
        wanted = classes[1]  # the user wants the second kind shown: the first is rejected
        result = engine.command("bring me a can", bank=bank, user=SimulatedUser(wanted, seed=3))
        first, accepted = result.responses[0].candidate, result.responses[1].candidate
        first_place = _on(engine, first)
        accepted_place = _on(engine, accepted)
    assert result.success, result.reason
    assert [r.accepted for r in result.responses] == [False, True]
    assert engine.kb.class_of(first) == classes[0] and engine.kb.class_of(accepted) == wanted
    shown_first = [s for s in _steps(result, "test_action") if s["candidate"] == first]
    assert [s["action"].lower() for s in shown_first] == ["take up", "take back", "put back"]
    assert all(s["status"] == "ACHIEVED" for s in shown_first)
    assert first_place and first_place != [engine.home], "the rejected can went back where it came from"
    assert accepted_place == [engine.home]
    assert result.goal == f"(on {accepted} {engine.home})"


@pytest.fixture(scope="module")
def idle_engine():
    with Engine("grocery", seed=0) as engine:
        yield engine


@pytest.mark.parametrize("text, reason", [
    ("", "empty"),
    ("the weather is lovely", "verb"),
    ("'); DROP TABLE tasks; --", ""),
])
def test_a_command_that_is_not_a_task_does_nothing(idle_engine, bank, text, reason):
    before = bank.tasks()
    result = idle_engine.command(text, bank=bank)
    assert result.status == "UNRESOLVED" and not result.report.actions
    assert reason.lower() in result.reason.lower()
    assert result.report.status == "UNRESOLVED" and not result.report.success
    assert bank.tasks() == before, "a command never changes the bank"


def test_an_ambiguous_command_with_no_one_to_ask_does_nothing(idle_engine, bank):
    result = idle_engine.command("bring me a can", bank=bank)
    assert result.status == "UNRESOLVED" and "ambiguous" in result.reason and not result.report.actions
    assert len(_steps(result, "grounded")[0]["classes"]) > 1


def test_a_task_this_robot_cannot_perform_is_reported(idle_engine, bank):
    result = idle_engine.command("please help me walk upstairs", bank=bank)
    assert result.classification.category == "support"
    assert result.status == "UNRESOLVED" and not result.report.actions
    assert "cannot perform" in result.reason


def test_knowplan_say_prints_each_step_and_exits_1_when_nothing_is_meant(tmp_path, capsys):
    from knowplan.cli import main

    TestActionBank(tmp_path / "tab.sqlite", init=True).close()
    code = main(["say", "grocery", "please give me a hamburger", "--db", str(tmp_path / "tab.sqlite")])
    lines = capsys.readouterr().out.splitlines()
    assert code == 1
    assert any(line.startswith("classified:  pass by the verb 'give'") for line in lines)
    path_line = next(line for line in lines if line.startswith("task path:"))
    assert path_line.endswith("test actions: Take up, Take back, Put down, Release")
    assert "hamburger" in path_line
    assert any(line.startswith("unresolved:  nothing in the store is meant") for line in lines)
