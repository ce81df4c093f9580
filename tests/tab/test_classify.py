"""The verb-based task classifier against the Test Action Bank thesis (chapters 3
and 5): Table 3.1, the similarities of Figure 3.6, the category of each of its
example commands, the WordNet mapping of verbs the table lacks, and bad input.

Real Link Grammar (Debian link-grammar) and real WordNet (Debian wordnet-base) throughout.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from tab import UNCLASSIFIED, CommandError, LanguageToolMissing, classify
from tab.classify import close_categories, cosine, similarities
from tab.lexicon import VerbTable, classifier_params, verb_table
from tab.parse import load_linkgrammar, nouns, parse, verbs
from tab.wordnet import check_wordnet_files, lemma

# Table 3.1 as printed in the thesis, over the nouns of eq. 3.1
EQ_3_1 = ("cup", "beer", "tool", "bed", "fridge", "box", "soup", "water", "apple", "stand", "sit", "walk")
PASS_ROW, MOVE_ROW = (1, 1, 1, 0, 0, 1, 1, 1, 1, 0, 0, 0), (0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0)
FEED_ROW, SUPPORT_ROW = (0, 1, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0), (0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1)
TABLE_3_1 = {"pass": PASS_ROW, "give": PASS_ROW, "bring": PASS_ROW, "move": MOVE_ROW, "take": MOVE_ROW,
             "carry": MOVE_ROW, "feed": FEED_ROW, "need": FEED_ROW, "drink": FEED_ROW, "support": SUPPORT_ROW,
             "stand": SUPPORT_ROW, "sit": SUPPORT_ROW}

# the thesis's example commands and their categories (sections 3.3.4 and 5.4)
THESIS_COMMANDS = {
    "Please give me a glass of water.": "pass",
    "Can you pass me the newspaper?": "pass",
    "Please bring me a cup of tea.": "pass",
    "Give me an apple.": "pass",
    "please bring me a glass of water": "pass",
    "could you give me a pint of beer": "pass",
    "please give me an apple": "pass",
    "please give me a hamburger": "pass",
    "give me some pizza": "pass",
    "bring me some salad": "pass",
    "Could you help me stand up?": "support",
    "Please help me sit down.": "support",
    "Help me walk to the upstairs.": "support",
    "Could you help me walk forward?": "support",
    "please help me walk downstairs": "support",
    "Please feed some pizza to me.": "feed",
    "I need some water.": "feed",
    "Could you help me drink my soup?": "feed",
    "Could you feed some more rice to me?": "feed",
    "Could you help me take this TV?": "move",
    "Please help me move this bed.": "move",
    "Help me carry this bucket of water.": "move",
    "Let us take the fridge together.": "move",
}


def test_the_feature_vectors_reproduce_table_3_1():
    table = verb_table()
    assert table.nouns == EQ_3_1
    assert {verb: table.vectors[verb] for verb in table.printed} == TABLE_3_1
    assert table.categories == {"pass": "pass", "move": "move", "feed": "feed", "support": "support"}
    # the text's own vectors of "move" and "pass" (section 3.2.2)
    assert table.vectors["move"] == (0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0)
    assert table.vectors["pass"] == (1, 1, 1, 0, 0, 1, 1, 1, 1, 0, 0, 0)


def test_the_similarities_of_a_pass_verb_are_those_of_figure_3_6():
    scores = similarities("bring")
    assert scores == {"pass": 1.0, "move": pytest.approx(0.377964, abs=1e-6),
                      "feed": pytest.approx(0.755929, abs=1e-6), "support": 0.0}
    assert cosine((0, 0), (1, 1)) == 0.0


@pytest.mark.parametrize("command,category", sorted(THESIS_COMMANDS.items()))
def test_each_example_command_of_the_thesis_gets_its_category(command, category):
    result = classify(command)
    assert result.category == category, result.reason
    assert result.similarity[category] == 1.0
    assert result.mapped_from is None and not result.ambiguous


def test_pass_me_a_cup_of_tea():
    result = classify("please pass me a cup of tea")
    assert (result.category, result.verb) == ("pass", "pass")
    assert result.clues.nouns == ("cup", "tea")
    assert result.similarity["pass"] == 1.0 and result.similarity["support"] == 0.0


@pytest.mark.parametrize("command,verb,known,category", [
    ("please hand me the soup can", "hand", "pass", "pass"),
    ("fetch a water bottle", "fetch", "bring", "pass"),
    ("could you lift this box", "lift", "move", "move"),
    ("I want an apple", "want", "need", "feed"),
])
def test_a_verb_the_table_lacks_is_mapped_through_wordnet(command, verb, known, category):
    table = verb_table()
    assert verb not in table.vectors
    result = classify(command)
    assert (result.mapped_from, result.verb, result.category) == (verb, known, category)
    assert "WordNet" in result.reason and verb in result.reason


@pytest.mark.parametrize("command,why", [
    # an object without a verb ("a glass of water") is an elided request now: tests/tab/test_frames.py
    ("help me", "carry another verb"),
    ("could you", "no"),
])
def test_a_command_without_a_usable_verb_is_unclassified_with_the_reason(command, why):
    result = classify(command)
    assert result.category == UNCLASSIFIED and not result.classified
    assert result.verb is None and why in result.reason


def test_a_verb_wordnet_cannot_map_is_unclassified_not_guessed():
    result = classify("please sing me a song")
    assert result.category == UNCLASSIFIED
    assert "'sing'" in result.reason and "WordNet reaches no sense of a table verb" in result.reason


def test_wordnet_maps_to_the_sense_of_a_table_verb_not_to_its_spelling():
    # "rise": its hypernym travel.v.01 has the lemma "move", but not the sense "cause to move"
    # (move.v.02) of "move this bed": never move; since the self-motion stage (issue 31) its
    # sense "rise to one's feet" (change_posture.v.01) makes it the support task it is
    rise = classify("help me rise from the chair")
    assert rise.category == "support" and "move.v.02" not in rise.reason and "self-motion" in rise.reason
    step = classify("help me step forward")
    assert (step.category, step.verb) == ("support", "walk") and "walk.v.01" in step.reason
    push = classify("help me push the sofa")
    assert (push.category, push.mapped_from, push.verb) == ("move", "push", "move")
    assert "move.v.02" in push.reason


def test_a_verb_governing_an_infinitive_carries_its_task():
    assert classify("I need some water").category == "feed"  # "need" with an object: Table 3.1's need
    stand = classify("I need to stand up")  # "need -I- stand": stand carries the task
    assert (stand.category, stand.verb) == ("support", "stand")
    drink = classify("I would like to drink some juice")
    assert (drink.category, drink.verb) == ("feed", "drink")


def test_light_verbs_name_no_task():
    result = classify("where is the kitchen")
    assert result.category == UNCLASSIFIED and "light_verbs" in result.reason


def test_full_width_letters_read_as_plain_ones():
    assert classify("\uff47\uff49\uff56\uff45 \uff4d\uff45 \uff41 \uff4d\uff55\uff47").category == "pass"


def test_a_shouted_command_is_read_in_lower_case():
    result = classify("GIVE ME THE SOUP CAN")
    assert (result.category, result.clues.nouns) == ("pass", ("soup can",))


def test_two_close_similarities_make_the_classification_ambiguous():
    assert close_categories({"pass": 0.714, "move": 0.756, "feed": 0.567, "support": 0.0}, 0.05) == ("move", "pass")
    assert close_categories({"pass": 1.0, "move": 0.378, "feed": 0.756, "support": 0.0}, 0.05) == ()
    base = verb_table()
    # a verb that collocates with the nouns of both "move" and "pass" (a table of our own, not the thesis's)
    table = VerbTable(base.nouns, {**base.vectors, "haul": (0, 0, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0)}, base.categories,
                      base.printed)
    result = classify("haul this box to the kitchen", table=table)
    assert result.category == "move" and result.ambiguous_between == ("move", "pass")
    narrow = classify("haul this box to the kitchen", table=table, params=replace(classifier_params(), ambiguity_margin=0.01))
    assert narrow.ambiguous_between == ()


def test_parts_of_speech_lemmas_phrasal_verbs_and_compound_nouns():
    parsed = parse("please pass me a cup of tea")
    pos = {w.text: w.pos for w in parsed.words}
    assert (pos["pass"], pos["cup"], pos["tea"], pos["please"]) == ("verb", "noun", "noun", "adverb")
    assert [v.lemma for v in verbs(parse("she brought me the cans"))] == ["bring"]
    assert [lemma for _, lemma in nouns(parse("she brought me the cans"))] == ["can"]
    assert [(v.lemma, v.particle) for v in verbs(parse("take up the red can quickly"))] == [("take", "up")]
    assert [(v.lemma, v.particle) for v in verbs(parse("put down the box"))] == [("put", "down")]
    assert ("pick", "up") in [(v.lemma, v.particle) for v in verbs(parse("would you mind picking up the coffee can"))]
    assert [lemma for _, lemma in nouns(parse("bring me the coffee can"))] == ["coffee can"]
    result = classify("take up the red can quickly")
    assert result.clues.adjectives == ("red",) and result.clues.adverbs == ("quickly",)
    assert result.clues.nouns == ("can",)  # the particle "up" is no adverb clue, "me" no noun


def test_polite_forms_and_pronoun_objects():
    for command in ("give me the mug", "please give me the mug", "could you give me the mug",
                    "would you mind giving me the mug", "can you please give me the mug"):
        result = classify(command)
        assert (result.category, result.verb, result.clues.nouns) == ("pass", "give", ("mug",)), command


@pytest.mark.parametrize("text", ["", "   \n\t ", None, 42])
def test_an_empty_or_non_text_command_is_a_command_error(text):
    with pytest.raises(CommandError, match="command: expected"):
        classify(text)


def test_a_ten_thousand_character_command_is_refused_naming_the_cap():
    cap = classifier_params().max_command_chars
    with pytest.raises(CommandError, match=f"10000 characters, more than the cap of {cap}") as info:
        classify("a" * 10_000)
    assert len(str(info.value)) < 400  # the message quotes the text cut short


def test_a_command_of_too_many_words_is_refused_naming_the_cap():
    cap = classifier_params().max_command_words
    with pytest.raises(CommandError, match=f"{cap + 1} words, more than the cap of {cap}"):
        classify(" ".join(["go"] * (cap + 1)))


def test_a_word_salad_the_parser_cannot_link_is_unclassified():
    result = classify("quickly a under quickly red tea walk the under table please red cup tea bring a bring me under of")
    assert result.category == UNCLASSIFIED and "links no structure" in result.reason


@pytest.mark.parametrize("text,char", [
    ("'); DROP TABLE tasks; --", ")"),
    ("give me X), shell(rm", ")"),
    ("bring me the can; halt.", ";"),
    ('give me "the" can', '"'),
    ("pass me a cup of tea\\", "\\"),
    ("pass me the tea \N{SLIGHTLY SMILING FACE}", "\N{SLIGHTLY SMILING FACE}"),
    ("give me the can\x00", "\x00"),
])
def test_sql_and_prolog_metacharacters_are_refused_naming_the_character(text, char):
    with pytest.raises(CommandError, match="not expected in a spoken sentence") as info:
        classify(text)
    assert repr(char) in str(info.value)


@pytest.mark.parametrize("text", ["das ist ein Haus", "je voudrais une pomme", "xqzv plorf blick",
                                  "\u8bf7\u7ed9\u6211\u4e00\u676f\u8336"])
def test_non_english_text_is_unclassified(text):
    result = classify(text)
    assert result.category == UNCLASSIFIED and "not English" in result.reason


def test_missing_parser_or_wordnet_names_the_debian_package(tmp_path: Path):
    with pytest.raises(LanguageToolMissing, match="python3-link-grammar"):
        load_linkgrammar(tmp_path / "linkgrammar")
    with pytest.raises(LanguageToolMissing, match="wordnet-base"):
        check_wordnet_files(tmp_path)
    assert lemma("brought", "v") == "bring"


def test_wordnet_lexnames_go_to_the_cache_folder_named_by_the_environment(tmp_path, monkeypatch):
    from tab.wordnet import _write_lexnames, cache_dir

    monkeypatch.setenv("KNOWPLAN_CACHE_DIR", str(tmp_path))
    assert cache_dir() == tmp_path / "wordnet"
    _write_lexnames(cache_dir())
    lines = (tmp_path / "wordnet" / "lexnames").read_text().splitlines()
    assert len(lines) == 45 and lines[29].split() == ["29", "verb.body", "2"]
