"""Classifier fixes found on development set B's misses (issue 31, fourth round), each on a
sentence written for this test (not taken from any labelled set of ``benchmarks/data``), to
show the mechanism, not the sentence. Real Link Grammar and real WordNet throughout.
"""

from __future__ import annotations

import pytest

from tab import UNCLASSIFIED, classify
from tab.parse import parse, verbs


def assert_category(command: str, category: str):
    """The command's category is ``category`` (a miss shows the classifier's reason); the result."""
    result = classify(command)
    assert result.category == category, result.reason
    return result


def _steps(result) -> list[str]:
    """The rule stages that decided; the learned stage (tab/learned.py) is always the last step."""
    assert result.steps[-1].startswith("learned: "), result.steps
    return [step.split(":", 1)[0] for step in result.steps[:-1]]


@pytest.mark.parametrize("command,category", [
    ("Don't just give me the jug, pour it into the sink.", "move"),
    ("Do not simply carry the lamp away, hand it to me.", "pass"),
])
def test_a_negated_imperative_with_adverbs_between_is_not_the_task(command, category):
    assert_category(command, category)


def test_a_verb_form_after_a_determiner_is_a_noun():
    parsed = parse("give me the washing")
    assert [v.lemma for v in verbs(parsed)] == ["give"]
    assert classify("After lunch, hand me my sewing.").category == "pass"


def test_a_gerund_named_for_its_act_sent_to_a_place_is_a_thing():
    assert_category("Carry the ironing up to the bedroom.", "move")
    assert classify("Give me a good scolding.").category == UNCLASSIFIED  # no path: an act, nothing handed


@pytest.mark.parametrize("command,category", [
    ("Push the footstool over to me.", "pass"),
    ("Carry that parcel over here, would you?", "pass"),
    ("Carry the shopping bags into the kitchen for me.", "move"),  # "for me": whom it serves, not the goal
])
def test_a_thing_moved_to_the_speaker_s_place_is_handed_over(command, category):
    result = assert_category(command, category)
    assert bool({"goal", "recipient"} & set(_steps(result))) == (category == "pass"), result.reason


@pytest.mark.parametrize("command,category", [
    ("The newspaper from the lounge, please.", "pass"),
    ("A blanket over here!", "pass"),
    ("my coat off the peg", "pass"),
    ("The jars into the cupboard, please.", "move"),  # a goal that is not the speaker: moved there
])
def test_a_fragment_s_source_or_the_speaker_s_place_asks_for_the_thing(command, category):
    assert_category(command, category)


@pytest.mark.parametrize("command,category", [
    ("Help me shuffle over to the armchair.", "support"),
    ("Can you help me get across to the window?", "support"),
    ("Help me carry the tray to the window.", "move"),  # something else moved: not the user's body
])
def test_the_speaker_going_to_a_place_moving_nothing_is_supported(command, category):
    assert_category(command, category)


@pytest.mark.parametrize("command,category", [
    ("Please help my grandmother into the armchair.", "support"),
    ("Help her with her porridge, please.", "feed"),
])
def test_the_person_helped_need_not_be_the_speaker(command, category):
    assert_category(command, category)


def test_telling_a_person_to_do_something_is_speech_not_a_task():
    result = classify("Ask her to bring the shopping in.")
    assert result.category == UNCLASSIFIED and _steps(result) == ["speech"], result.reason
    # told by someone else: a report, the request is elsewhere in the sentence
    told = classify("The nurse told me to rest, so please pass me my book.")
    assert told.category == "pass", told.reason


def test_spoken_contractions_of_out_of_are_read_as_their_words():
    assert_category("help me get outta this chair", "support")


def test_a_verb_form_modifying_a_noun_is_no_verb():
    parsed = parse("wipe the dining table")
    assert [v.lemma for v in verbs(parsed)] == ["wipe"]


def test_a_clause_opened_by_a_conjunction_through_its_auxiliary_tells_only():
    assert_category("Now that I am standing up, pass me my stick.", "pass")


def test_no_subject_across_a_comma():
    assert_category("After lunch, take me over to the garden bench.", "support")


@pytest.mark.parametrize("command", ["Did you carry the boxes upstairs?", "Where did I put my cup?",
                                     "Do you know how to walk on stilts?"])
def test_a_question_with_do_support_asks_for_information(command):
    assert_category(command, UNCLASSIFIED)


def test_do_support_carrying_a_request_is_still_a_request():
    assert_category("Do you mind handing me the pepper?", "pass")


@pytest.mark.parametrize("command,category", [
    ("Please feed the goldfish.", UNCLASSIFIED),
    ("Walk the puppy to the park.", UNCLASSIFIED),
    ("Feed me the fish, please.", "feed"),  # the speaker is fed
    ("Help me walk to the park.", "support"),
])
def test_an_animal_fed_or_walked_is_no_task_for_the_user(command, category):
    assert_category(command, category)


@pytest.mark.parametrize("command,category", [
    ("I'd love a mug of cocoa.", "pass"),  # the mug is handed over, with what it holds
    ("I'd love a conversation.", UNCLASSIFIED),  # no thing to be given
    ("I really need your arm now.", "support"),  # the addressee's body
    ("I'd like the garden chair carried inside.", "move"),  # the participle after the compound is the task
])
def test_what_a_desire_asks_for(command, category):
    assert_category(command, category)


@pytest.mark.parametrize("command,category", [
    ("The porridge - my hands are shaking too much.", "feed"),
    ("The steps - I'm scared of falling.", "support"),
])
def test_a_spaced_dash_joins_clauses_like_a_comma(command, category):
    assert_category(command, category)


@pytest.mark.parametrize("command,category", [
    ("Take the parcel off the mat and pass it over to me.", "pass"),  # the last verb's goal: the speaker
    ("Pick up the cushions off the floor and put them on the sofa.", "move"),
])
def test_where_the_thing_ends_is_the_last_conjoined_verb_s_goal(command, category):
    assert_category(command, category)


@pytest.mark.parametrize("command", ["Never mind then.", "Not the tea.", "Wait!", "No thanks."])
def test_a_refusal_or_a_one_word_imperative_is_no_fragment_asking_for_a_thing(command):
    result = classify(command)
    assert result.category == UNCLASSIFIED and "fragment" not in _steps(result), result.reason
    assert classify("Blanket!").category == "pass"  # a noun in WordNet's corpus


def test_a_word_the_corpus_uses_ten_times_more_as_a_verb_is_a_verb_alone():
    from tab.fragments import _used_as_verb

    parsed = parse("stay with the tea sip")
    used = {w.text: _used_as_verb(w) for w in parsed.words}
    assert used["stay"] and not used["tea"] and not used["sip"]  # "sip": 7 verb to 2 noun uses


@pytest.mark.parametrize("command", ["The light switch, please.", "The lamp in the study!", "The thermostat."])
def test_a_fragment_naming_a_thing_operated_where_it_is_asks_for_none_of_the_tasks(command):
    result = classify(command)
    assert result.category == UNCLASSIFIED and "operated where it is" in result.reason, result.reason
    assert classify("The cushion, please.").category == "pass"


@pytest.mark.parametrize("command", ["The armchair, please, my legs are aching.", "The bathroom, quickly!"])
def test_a_fragment_naming_furniture_or_a_room_asks_to_be_taken_there(command):
    assert_category(command, "support")


def test_near_or_by_a_place_is_a_destination():
    assert_category("Stack the cushions near the fireplace.", "move")


@pytest.mark.parametrize("command,category", [
    ("Hold the bowl steady so that I can eat.", "feed"),  # a thing held for eating
    ("Hold my arm while I stand up.", "support"),  # the body held
])
def test_a_thing_held_is_held_for_the_purpose_its_clause_names(command, category):
    assert_category(command, category)


def test_one_word_asked_for_alone_names_a_thing_when_its_noun_sense_is_physical():
    result = classify("Portable!")
    assert result.category == "pass" and "fragment" in _steps(result), result.reason
    assert classify("Quiet, please!").category == UNCLASSIFIED  # a noun of no physical thing
    assert classify("Higher, please.").category == UNCLASSIFIED  # no noun at all
