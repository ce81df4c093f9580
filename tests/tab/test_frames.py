"""The second round of classifier stages (issue 31: ``tab/frames.py``, the speech stage of
``tab/stages.py``), one test per fixed kind, on sentences written for these tests (not taken
from any labelled set of ``benchmarks/data``), each stage named in the classification's
``steps``. Real Link Grammar and real WordNet throughout.
"""

from __future__ import annotations

import pytest

from tab import UNCLASSIFIED, CommandError, classify


def _steps(result) -> list[str]:
    """The rule stages that decided; the learned stage (tab/learned.py) is always the last step."""
    assert result.steps[-1].startswith("learned: "), result.steps
    return [step.split(":", 1)[0] for step in result.steps[:-1]]


@pytest.mark.parametrize("command", ["Remind me to take my tablets.", "remind me to walk the dog",
                                     "Could you remind me to drink my tea?"])
def test_remind_me_to_is_a_speech_act_not_the_task_it_names(command):
    result = classify(command)
    assert result.category == UNCLASSIFIED and _steps(result) == ["speech"], result.reason
    assert "remind" in result.reason


@pytest.mark.parametrize("command", ["I want to lie down.", "I want to lie down", "I'd like to lie down."])
def test_a_full_stop_does_not_turn_wanting_to_lie_down_into_feed(command):
    result = classify(command)
    assert result.category == "support", result.reason
    assert "lie_down" in result.reason


@pytest.mark.parametrize("command", ["¿Dónde está la cocina?", "¡Hola!", "¿Puedes ayudarme?"])
def test_inverted_marks_are_read_and_foreign_text_is_unclassified(command):
    result = classify(command)  # no CommandError
    assert result.category == UNCLASSIFIED


def test_other_characters_are_still_refused():
    with pytest.raises(CommandError, match="QUOTATION MARK"):
        classify('bring me the "red" cup')


@pytest.mark.parametrize("command,category", [
    ("I need help carrying the laundry basket.", "move"),
    ("Can I get some help eating my lunch?", "feed"),
    ("Could I have some help with my porridge?", "feed"),
    ("I want the armchair moved to the window.", "move"),
])
def test_a_desire_for_help_or_for_a_thing_done_reads_the_verb_it_carries(command, category):
    result = classify(command)
    assert result.category == category, result.reason
    assert "desire" not in _steps(result)


@pytest.mark.parametrize("command,category", [
    ("Could I trouble you for a spoon?", "pass"),
    ("Can I bother you for some soup?", "feed"),
])
def test_could_i_trouble_you_for_x_asks_for_x(command, category):
    result = classify(command)
    assert result.category == category and _steps(result)[:2] == ["desire", "object"], result.reason


@pytest.mark.parametrize("command", ["Let's move on to the weather.", "Stand by for a moment."])
def test_an_intransitive_phrasal_verb_is_its_wordnet_unit_not_its_table_head(command):
    result = classify(command)
    assert result.category == UNCLASSIFIED, result.reason
    assert "table" not in _steps(result)


def test_a_particle_before_a_physical_object_keeps_the_table_verb():
    result = classify("Pass over the newspaper, please.")
    assert result.category == "pass" and _steps(result) == ["table"], result.reason


@pytest.mark.parametrize("command,category", [
    ("Snag me a pear.", "pass"),
    ("Toss me a towel.", "pass"),
    ("Slurp this soup with me.", "feed"),
    ("Munch these biscuits with me.", "feed"),
])
def test_a_verb_outside_the_table_is_read_by_its_wordnet_file_and_arguments(command, category):
    result = classify(command)
    assert result.category == category and _steps(result) == ["arguments"], result.reason


@pytest.mark.parametrize("command", ["I can't stand the noise.", "I can't hold the spoon."])
def test_a_negated_verb_with_an_object_is_never_the_task(command):
    result = classify(command)
    assert result.category == UNCLASSIFIED, result.reason


def test_a_negated_verb_of_the_body_is_still_asked_for():
    result = classify("I can't get up, help me.")
    assert result.category == "support", result.reason


@pytest.mark.parametrize("command", ["That song really moved me.", "The dog took my slipper."])
def test_a_third_party_subject_makes_a_statement_not_a_command(command):
    result = classify(command)
    assert result.category == UNCLASSIFIED, result.reason
    assert "table" not in _steps(result)


@pytest.mark.parametrize("command", ["Give me a moment.", "Take care of yourself.",
                                     "Give me some information about the weather."])
def test_an_object_that_is_no_physical_thing_is_rejected(command):
    result = classify(command)
    assert result.category == UNCLASSIFIED and _steps(result)[-1] == "physical", result.reason


def test_a_portion_taken_by_mouth_is_fed_whatever_the_verb():
    result = classify("Give me a spoonful of rice.")
    assert result.category == "feed" and _steps(result) == ["table", "portion"], result.reason


@pytest.mark.parametrize("command", ["Hold the glass to my lips.", "The cup to my mouth, please."])
def test_something_sent_to_the_speakers_mouth_is_fed(command):
    result = classify(command)
    assert result.category == "feed", result.reason
    assert "mouth" in result.reason or "lip" in result.reason


@pytest.mark.parametrize("command,category", [
    ("A cushion, please.", "pass"),
    ("The remote control?", "pass"),
    ("Another mouthful, please.", "feed"),
    ("water please", "feed"),
    ("Down the stairs, please.", "support"),
    ("Out of this chair, please.", "support"),
    ("The lamp into the bedroom, please.", "move"),
])
def test_a_fragment_is_the_request_with_its_verb_left_out(command, category):
    result = classify(command)
    assert result.category == category and "fragment" in _steps(result), result.reason


@pytest.mark.parametrize("command", ["hello robot", "good morning", "thank you", "please"])
def test_a_greeting_or_a_thanks_is_no_fragment_request(command):
    assert classify(command).category == UNCLASSIFIED


def test_the_addressees_arm_supports_the_user():
    result = classify("Please give me your hand while I climb the stairs.")
    assert result.category == "support" and _steps(result)[-1] == "object", result.reason


def test_the_first_sentence_that_names_a_task_gives_it():
    result = classify("I am so hungry today. Can I get some help with my soup?")
    assert result.category == "feed" and result.text.startswith("I am so hungry"), result.reason
    assert _steps(result)[0] == "help"


@pytest.mark.parametrize("command,category", [("giv me the mug plz", "pass"), ("i want the red cup", "pass")])
def test_text_message_spellings_and_a_lowercase_i(command, category):
    assert classify(command).category == category


@pytest.mark.parametrize("command,category", [("let me lean on you", "support"),
                                              ("Help me step down from the kerb.", "support"),
                                              ("I need these chairs stacked in the hall.", "move")])
def test_leaning_on_the_robot_a_physical_path_and_a_participles_object(command, category):
    result = classify(command)
    assert result.category == category, result.reason


def test_a_sentence_too_long_to_link_is_read_clause_by_clause():
    result = classify("I know it is late and you must be tired after such a long day, but could you please "
                      "bring me a glass of water?")
    # "addressed" (tests/tab/test_generalise.py): "could you bring" decides before "know"
    assert result.category == "pass" and _steps(result) in (["table"], ["addressed", "table"]), result.reason


def test_going_to_as_a_future_is_no_walk():
    assert classify("I'm going to sneeze.").category == UNCLASSIFIED
    assert classify("I want to go to the garden.").category == "support"
