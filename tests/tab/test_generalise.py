"""Classifier fixes found on the development set's misses (issue 31, third round), each on a
sentence written for this test (not taken from any labelled set of ``benchmarks/data``), to
show the mechanism, not the sentence. Real Link Grammar and real WordNet throughout.
"""

from __future__ import annotations

import pytest

from tab import UNCLASSIFIED, classify


def _steps(result) -> list[str]:
    """The rule stages that decided; the learned stage (tab/learned.py) is always the last step."""
    assert result.steps[-1].startswith("learned: "), result.steps
    return [step.split(":", 1)[0] for step in result.steps[:-1]]


@pytest.mark.parametrize("command", ["Blankets! it is cold in here", "Scissors, please."])
def test_a_capitalised_one_word_request_is_read_in_lower_case(command):
    result = classify(command)
    assert result.category == "pass" and _steps(result)[-2:] == ["fragment", "object"], result.reason


def test_an_adjective_after_a_determiner_ending_a_fragment_names_the_thing():
    result = classify("The portable, please, the battery of mine died")
    assert result.category == "pass" and "fragment: 'portable'" in result.reason, result.reason
    assert classify("The good, please").category == UNCLASSIFIED  # no physical thing named


def test_an_object_the_parser_left_unlinked_still_makes_the_verb_move_it():
    # "the stool" links to nothing; without it "scoot" would be the user's self-motion (support)
    result = classify("scoot the stool a little to the right")
    assert result.category == "move" and "'stool'" in result.reason, result.reason
    assert classify("Scoot over a bit").category == "support"  # no object: the user moves


@pytest.mark.parametrize("command,category", [
    ("I've been standing in the queue all day, so would you help me eat my dinner?", "feed"),  # not "stand"
    ("When you walk past the kitchen, could you take these plates there?", "move"),  # not "walk"
])
def test_the_verbs_asked_of_the_robot_decide_before_those_that_tell(command, category):
    result = classify(command)
    assert result.category == category and _steps(result)[0] == "addressed", result.reason


def test_a_subordinate_clause_is_never_the_request_and_a_linking_verb_tells_a_state():
    from tab.frames import addressed, in_subordinate_clause, told_about
    from tab.parse import parse, verbs

    parsed = parse("could you fetch my coat when you go out")
    by_lemma = {v.lemma: v for v in verbs(parsed)}
    assert in_subordinate_clause(parsed, by_lemma["go"].index) and not addressed(parsed, by_lemma["go"].index)
    assert addressed(parsed, by_lemma["fetch"].index)
    parsed = parse("I get dizzy on the stairs")
    get = next(v for v in verbs(parsed) if v.lemma == "get")
    assert "adjective 'dizzy'" in told_about(parsed, get)


@pytest.mark.parametrize("command", ["I must give the credit to you", "I want to hand this letter to you",
                                     "Shall I pass the salt to you?"])
def test_a_thing_sent_to_the_addressee_is_no_task_asked_of_the_robot(command):
    result = classify(command)
    assert result.category == UNCLASSIFIED, result.reason
    assert classify("Could you give the cup to me").category == "pass"


def test_a_bare_infinitive_the_parser_left_unlinked_is_the_carried_verb():
    from tab.parse import parse, verbs

    parsed = parse("help us hobble over to the car")  # the parser links "hobble" to nothing
    assert [v.lemma for v in verbs(parsed)] == ["help", "hobble"]
    result = classify("help us hobble over to the car")
    assert result.category == "support" and "'hobble'" in result.reason, result.reason
    assert [v.lemma for v in verbs(parse("give me the sugar"))] == ["give"]


@pytest.mark.parametrize("command,category", [
    ("These shoes belong under the bed", "move"), ("The milk goes in the fridge", "move"),
    ("The keys are on the table", UNCLASSIFIED),  # "be" says where it is
    ("My daughter goes to the park", UNCLASSIFIED), ("The dog needs to go outside", UNCLASSIFIED),  # movers
    ("The towel belongs to my husband", UNCLASSIFIED),  # a person is no place: whose it is
])
def test_a_thing_the_subject_of_a_verb_of_motion_or_position_to_a_place_is_to_be_moved(command, category):
    result = classify(command)
    assert result.category == category, result.reason
    assert (_steps(result) == ["place"]) == (category == "move"), result.reason


def test_a_phrasal_verb_that_maps_nowhere_keeps_its_table_head_along_a_physical_path():
    result = classify("please take me off to bed")  # "to bed": an idiom of the parser's dictionary
    assert result.category == "support" and "head 'take'" in result.reason, result.reason


def test_a_move_verb_without_an_object_whose_path_leads_to_no_place_is_a_figure_of_speech():
    result = classify("bring me up to speed on the weather")
    assert result.category == UNCLASSIFIED and "figure of speech" in result.reason, result.reason


@pytest.mark.parametrize("command,category", [("give me a hand with these boxes", "move"),
                                              ("could you give me a hand with my dinner", "feed"),
                                              ("lend me a hand with my homework", UNCLASSIFIED),
                                              ("give me your hand", "support"), ("pass me a hand towel", "pass")])
def test_an_indefinite_body_part_given_is_help_lent_and_its_with_says_the_task(command, category):
    result = classify(command)
    assert result.category == category, result.reason


def test_a_thing_that_went_somewhere_or_a_request_beside_it_is_no_place_stage():
    result = classify("My keys slipped under the sofa, could you fetch them")
    assert result.category == "pass" and "place" not in _steps(result), result.reason
    result = classify("The suitcase needs to go downstairs, could you help?")  # "help" asks nothing of its own
    assert result.category == "move" and _steps(result) == ["place"], result.reason


def test_the_speaker_as_recipient_is_not_the_body_moved():
    result = classify("could you pour me a mug of cocoa")  # "pour" -> move; "me" receives the mug
    assert result.category == "pass" and "recipient" in _steps(result), result.reason


def test_english_typed_in_haste_is_english_when_every_unknown_word_is_one_slip_away():
    result = classify("brng the blnket")  # 2 of 3 words unknown, both one slip from English
    assert result.category == "pass" and _steps(result)[0] == "spelling", result.reason
    for foreign in ("Gib mir bitte das Glas", "Dammi il bicchiere per favore"):  # not every word respelled
        assert classify(foreign).reason.startswith("not English"), foreign
