"""The robot asks back on the real engine (issue 31): an ambiguous "bring me a can" is asked
about and the answer grounded; answers that fit none are asked again at most twice, then the
command ends UNRESOLVED with the reason; an object the store lacks is answered with what it
has of the nearest kind. grocery.yaml, real planners and PyBullet."""

from __future__ import annotations

import pytest

from knowplan import Engine
from tab.bank import TestActionBank
from tab.dialogue import GivenAnswers, ScriptedUser


@pytest.fixture(scope="module")
def bank(tmp_path_factory):
    return TestActionBank(tmp_path_factory.mktemp("tab") / "tab.sqlite", init=True)


@pytest.fixture(scope="module")
def idle_engine():
    with Engine("grocery", seed=0) as engine:
        yield engine


def _steps(result, kind):
    return [step for step in result.report.commands if step["step"] == kind]


def test_answers_that_fit_none_are_asked_again_twice_then_unresolved(idle_engine, bank):
    user = GivenAnswers(["yes please", "the can", "'); DROP TABLE tasks; --"])
    result = idle_engine.command("bring me a can", bank=bank, user=user)
    assert result.status == "UNRESOLVED" and not result.report.actions
    assert result.questions == 3 and len(user.questions) == 3
    assert "no answer fit the question after 3 questions" in result.reason and "CommandError" in result.reason
    asked = _steps(result, "question")
    assert asked[0]["text"].startswith("Which one: the ") and " or the " in asked[0]["text"]
    assert asked[1]["text"].startswith("Sorry, 'yes please' names none of the options.")
    assert [a["chosen"] for a in _steps(result, "answer")] == [None, None, None]
    assert [s["text"] for s in _steps(result, "say")] == [q["text"] for q in asked]  # each question is spoken


def test_an_unknown_object_is_answered_with_the_nearest_kind(idle_engine, bank):
    result = idle_engine.command("bring me a banana", bank=bank)
    assert result.status == "UNRESOLVED" and not result.report.actions
    assert result.reason.startswith("nothing in the store is meant") and "nearest kind" in result.reason
    said = _steps(result, "say")
    assert said and said[0]["text"].startswith("There is no banana here. Of the nearest kind the store has the ")


def test_wants_soda_can_is_asked_once_and_gets_a_soda_can(bank):
    with Engine("grocery", seed=0) as engine:
        user = ScriptedUser("SodaCan", classes_of=engine.kb.ontology.ancestors)
        result = engine.command("could you bring me a can", bank=bank, user=user)
        delivered = [a["I"] for a in engine.kb.ask("on_physical", "I", engine.home)]
    assert result.success, result.reason
    assert result.questions == 1 and _steps(result, "answer")[0]["chosen"] == "SodaCan"
    assert any(engine.kb.class_of(i) == "SodaCan" for i in delivered)
    assert not _steps(result, "test_action"), "asked, not shown: no candidate carried to the counter and back"
    assert len(result.report.actions) < 17
