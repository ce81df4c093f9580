"""The classifier's stages after the Table 3.1 cosine (issue 31), each on sentences written for
these tests (not taken from benchmarks/data/commands.yaml), one group per failure kind, and
each stage named in the classification's ``steps`` so a miss can be read.

Real Link Grammar and real WordNet throughout.
"""

from __future__ import annotations

import pytest

from tab import UNCLASSIFIED, CommandError, classify
from tab.spelling import consonants, correction, edits1
from tab.stages import column_categories
from tab.lexicon import verb_table


def _steps(result) -> list[str]:
    """The rule stages that decided; the learned stage (tab/learned.py) is always the last step."""
    assert result.steps[-1].startswith("learned: "), result.steps
    return [step.split(":", 1)[0] for step in result.steps[:-1]]


@pytest.mark.parametrize("command,category", [
    ("I'd like a bottle of juice", "pass"),
    ("I want the tea box", "pass"),
    ("may I have the cereal box", "pass"),
    ("could I have a coffee can", "pass"),
    ("I would love a soda can", "pass"),
    ("I'd really like the cookie box, please", "pass"),
    ("I'd like my lunch now", "feed"),
    ("I want my breakfast", "feed"),
    ("may I have a spoonful of porridge", "feed"),
])
def test_a_desire_or_permission_construction_asks_to_be_given_the_object(command, category):
    result = classify(command)
    assert result.category == category, result.reason
    assert _steps(result)[:2] == ["desire", "object"]


def test_a_liking_without_a_modal_states_a_taste_and_asks_nothing():
    result = classify("I like cats")
    assert result.category == UNCLASSIFIED and "desire" not in _steps(result)


@pytest.mark.parametrize("command,unit", [
    ("could you help me go down the stairs", "go_down"),
    ("help me get up please", "get_up"),
    ("I want to lie down", "lie_down"),
    ("help me get out of the chair", "get_out"),
])
def test_a_phrasal_verb_is_one_wordnet_verb_and_moves_the_user(command, unit):
    result = classify(command)
    assert result.category == "support", result.reason
    assert f"phrasal: " in result.reason and unit in result.reason and "self-motion" in result.reason


@pytest.mark.parametrize("command", ["help me up the stairs", "help me into bed", "help me onto the chair",
                                     "help me off the floor", "would you mind helping me up"])
def test_help_me_along_a_path_is_support(command):
    result = classify(command)
    assert result.category == "support" and _steps(result) == ["frame"], result.reason


@pytest.mark.parametrize("command", ["turn off the lights", "turn on the radio", "switch off the television",
                                     "wash the dishes", "please sing me a lullaby"])
def test_a_verb_far_from_every_table_verb_is_rejected(command):
    result = classify(command)
    assert result.category == UNCLASSIFIED and _steps(result)[-1] == "rejected", result.reason


def test_rejection_counts_only_the_dominant_senses():
    # "turn": 187 of its tagged uses "change orientation", 8 "cause to rotate" (-> move.v.02)
    assert "dominant senses" in classify("turn the page").reason


@pytest.mark.parametrize("command,category,stage", [
    ("grab me a coffee can", "pass", "recipient"),
    ("grab the mug for me", "pass", "recipient"),
    ("please snatch up the cookie box for me", "pass", "recipient"),
])
def test_the_speaker_as_recipient_makes_a_mapped_verb_pass(command, category, stage):
    result = classify(command)
    assert result.category == category and stage in _steps(result), result.reason


@pytest.mark.parametrize("command,category", [
    ("help me with my meal", "feed"),
    ("help me finish my porridge", "feed"),
    ("help me with the wardrobe", "move"),
    ("help me turn the table around", "move"),
])
def test_the_object_noun_says_the_category_when_the_verb_does_not(command, category):
    result = classify(command)
    assert result.category == category and "object" in _steps(result), result.reason


def test_the_object_columns_come_from_table_3_1_through_wordnet():
    table = verb_table()
    assert column_categories("apple", table)[0] == ("pass", "feed")  # a noun of eq. 3.1 itself
    assert column_categories("mug", table)[0] == ("pass",)  # drinking vessel, like "cup"
    assert column_categories("breakfast", table)[0] == ("pass", "feed")  # nutriment, like "soup"
    assert column_categories("sofa", table)[0] == ("support",)  # a seat, like "sit"
    assert column_categories("wardrobe", table)[0] == ("move",)  # furniture, like "bed"
    assert column_categories("idea", table) == ((), "")


def test_an_object_the_verb_moves_never_makes_it_support():
    result = classify("please shove the sofa")  # shove -> move; the sofa is moved, not the user
    assert result.category == "move", result.reason


@pytest.mark.parametrize("command,category,slip", [
    ("brign me the mug", "pass", "'brign' as 'bring'"),
    ("pass me teh cereal box", "pass", "'teh' as 'the'"),
    ("help me stnd up", "support", "'stnd' as 'stand'"),
    ("feeed me please", "feed", "'feeed' as 'feed'"),
])
def test_a_typing_slip_is_respelled_before_the_stages(command, category, slip):
    result = classify(command)
    assert result.category == category and result.steps[0].startswith("spelling") and slip in result.reason


@pytest.mark.parametrize("command,category,slips", [
    ("hlp me wlk to the bthroom", "support", ("'hlp' as 'help'", "'bthroom' as 'bathroom'")),  # 'hlp' left unlinked
    ("gve me the sugr", "pass", ("'gve' as 'give'", "'sugr' as 'sugar'")),
])
def test_dropped_vowels_are_respelled_keeping_the_consonants_typed(command, category, slips):
    result = classify(command)
    assert result.category == category and all(slip in result.reason for slip in slips), result.reason


def test_a_respelling_keeps_the_typed_consonants_then_the_lemma():
    assert correction("mlk") == "milk" and correction("tisue") == "tissue"  # not "elk" or "issue"
    assert correction("drnk") == "drink"  # the lemma, not "drank" (the same SemCor count)
    assert consonants("watter") == consonants("watr") == "wtr"


def test_the_respelling_tries_swaps_first_and_leaves_nonsense_alone():
    assert edits1("teh")["the"] == 0 and edits1("stnd")["stand"] == 2
    assert correction("qzxv") is None
    assert classify("xqzv plorf blick").category == UNCLASSIFIED  # still not English


def test_long_and_polite_commands_keep_the_verb_of_the_table():
    result = classify("when you have a moment, could you help me carry this heavy box to the kitchen")
    assert result.category == "move" and _steps(result) == ["table"]


def test_bad_input_is_still_refused_with_the_same_errors():
    with pytest.raises(CommandError, match="not expected in a spoken sentence"):
        classify("I'd like the mug; DROP TABLE tasks")


def test_needing_an_object_asks_for_it_and_food_keeps_the_table_s_feed():
    box = classify("I need the cookie box")
    assert box.category == "pass" and box.steps[0].startswith("desire")
    water = classify("I really need a glass of juice")  # the glass -> "cup": pass; juice is not asked by it
    assert water.category == "pass"
    soup = classify("we need some porridge")
    assert (soup.category, soup.verb, soup.mapped_from) == ("feed", "need", None)  # Table 3.1's own need row


def test_a_move_verb_whose_object_is_the_speaker_moves_the_user():
    result = classify("please take me to the kitchen")
    assert result.category == "support" and result.steps[-2].startswith("object: the speaker")


@pytest.mark.parametrize("command,category", [("gimme the tea box", "pass"), ("I wanna sit down", "support"),
                                              ("lemme stand up", "support")])
def test_spoken_contractions_are_read_as_their_words(command, category):
    assert classify(command).category == category
