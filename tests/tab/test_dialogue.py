"""The robot asks back (issue 31): the question, answers by class name / ordinal / colour,
answers that fit none, the scripted user, and the nearest kind of an object the store lacks.
Real WordNet and the real Link Grammar check of the answer's text."""

from __future__ import annotations

import pytest

from core.errors import OptionError
from tab.dialogue import GivenAnswers, Option, ScriptedUser, colour_name, nearest_kinds, question, resolve

OPTIONS = [Option("TinOfBeans", "tin of beans", "orange"), Option("JarOfHoney", "jar of honey", "yellow"),
           Option("TinOfPeas", "tin of peas", "green")]


def test_the_question_names_every_option():
    assert question(OPTIONS) == "Which one: the tin of beans, the jar of honey or the tin of peas?"
    assert question(OPTIONS[:1]) == "Which one: the tin of beans?"


@pytest.mark.parametrize("answer,index", [
    ("the jar of honey", 1), ("honey please", 1), ("peas", 2), ("the tin of peas, thanks", 2),
    ("the second", 1), ("the last one", 2), ("number 1", 0), ("the first one please", 0),
    ("the green one", 2), ("the yellow one", 1),
])
def test_an_answer_is_read_in_the_context_of_the_question(answer, index):
    chosen, why = resolve(answer, OPTIONS)
    assert chosen == index, why


@pytest.mark.parametrize("answer,why", [
    ("the tin", "fits 2 options"),  # two tins: the answer does not tell them apart
    ("the blue one", "0 options are blue"),
    ("the fifth", "no option 5"),
    ("yes", "names none"),
    ("", "CommandError"),
    ("'); DROP TABLE tasks; --", "CommandError"),
])
def test_an_answer_that_fits_none_says_why(answer, why):
    chosen, reason = resolve(answer, OPTIONS)
    assert chosen is None and why in reason


def test_colours_are_named_by_the_nearest_basic_colour_term():
    assert colour_name((0.8, 0.1, 0.1)) == "red" and colour_name((0.2, 0.6, 0.3)) == "green"
    assert colour_name(None) is None


@pytest.mark.parametrize("style,said", [("name", "the tin of peas, please"), ("ordinal", "the third"),
                                        ("colour", "the green one")])
def test_the_scripted_user_names_what_it_wants_in_its_style(style, said):
    user = ScriptedUser("TinOfPeas", style=style)
    answer = user.answer(question(OPTIONS), OPTIONS)
    assert answer == said and resolve(answer, OPTIONS)[0] == 2


def test_the_scripted_user_accepts_a_subclass_and_says_so_when_nothing_fits():
    ancestors = {"TinOfPeas": ("TinOfPeas", "Tin", "Item"), "TinOfBeans": ("TinOfBeans", "Tin", "Item"),
                 "JarOfHoney": ("JarOfHoney", "Jar", "Item")}
    assert ScriptedUser("Jar", classes_of=ancestors.__getitem__).answer("?", OPTIONS) == "the jar of honey, please"
    assert resolve(ScriptedUser("Bottle").answer("?", OPTIONS), OPTIONS)[0] is None
    with pytest.raises(OptionError, match="style"):
        ScriptedUser("Tin", style="shouting")
    mixed = [ScriptedUser("TinOfPeas", seed=s, style="mixed").answer("?", OPTIONS) for s in range(6)]
    assert all(resolve(a, OPTIONS)[0] == 2 for a in mixed) and len(set(mixed)) > 1


def test_given_answers_run_out_into_an_empty_answer():
    user = GivenAnswers(["the second"])
    assert user.answer("q1", OPTIONS) == "the second" and user.answer("q2", OPTIONS) == ""
    assert user.questions == ["q1", "q2"]


def test_the_nearest_kind_of_an_unknown_object_comes_from_wordnet():
    labels = {"TinOfPeas": "tin of peas", "Hammer": "hammer", "Towel": "towel", "Loaf": "loaf of bread"}
    assert nearest_kinds("banana", labels, 2) == ["TinOfPeas", "Loaf"]
    assert nearest_kinds("screwdriver", labels, 1) == ["Hammer"]
    assert nearest_kinds("xqzv", labels) == []
