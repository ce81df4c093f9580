"""Classifier fixes found on the development set's misses (issue 31, third round), each on a
sentence written for this test (not taken from any labelled set of ``benchmarks/data``), to
show the mechanism, not the sentence. Real Link Grammar and real WordNet throughout.
"""

from __future__ import annotations

import pytest

from tab import UNCLASSIFIED, classify


def _steps(result) -> list[str]:
    return [step.split(":", 1)[0] for step in result.steps]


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
