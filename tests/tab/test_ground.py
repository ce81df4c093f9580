"""Grounding on real KBs built from scene files: the nouns of a command resolved through
the ontology's classes (split CamelCase, subclasses, synonyms) to instances, the place
from the KB's roles, and the goal of an unambiguous grounding. The renamed scene of
tests/e2e/scenes shows nothing about the grocery store is in the code."""

from __future__ import annotations

import pytest

from tab import GroundingError, classify, goal_for, ground
from tab.ground import words_of


def test_class_names_read_as_words():
    assert words_of("CoffeeCan") == "coffee can"
    assert words_of("TVStand") == "tv stand"
    assert words_of("Mug") == "mug"


def test_a_coffee_can_grounds_to_a_coffee_can_delivered_home(grocery_kb):
    grounding = ground(classify("please bring me a coffee can"), grocery_kb)
    coffee_cans = grocery_kb.individuals("CoffeeCan")
    assert len(coffee_cans) == 2
    assert [c.instance for c in grounding.candidates] == coffee_cans  # the KB's order
    assert {c.cls for c in grounding.candidates} == {"CoffeeCan"}
    assert not grounding.ambiguous and "any of 2" in grounding.reason  # "a coffee can": any one will do
    assert grounding.place == grocery_kb.with_role("home")[0]
    assert goal_for(grounding) == f"(on {coffee_cans[0]} {grounding.place})"


def test_the_coffee_can_with_two_coffee_cans_is_ambiguous(grocery_kb):
    grounding = ground(classify("bring me the coffee can"), grocery_kb)
    assert grounding.ambiguous and grounding.instance is None
    assert {c.instance for c in grounding.candidates} == set(grocery_kb.individuals("CoffeeCan"))
    with pytest.raises(GroundingError, match="2 instances of CoffeeCan"):
        goal_for(grounding)


def test_a_can_means_every_subclass_of_can_and_is_ambiguous(grocery_kb):
    grounding = ground(classify("bring me a can"), grocery_kb)
    assert grounding.ambiguous
    expected = {i for i in grocery_kb.individuals("Item") if grocery_kb.ontology.is_subclass(grocery_kb.class_of(i), "Can")}
    assert {c.instance for c in grounding.candidates} == expected
    assert len({c.cls for c in grounding.candidates}) > 1
    assert all("subclass of Can" in c.why for c in grounding.candidates)
    with pytest.raises(GroundingError, match="classes"):
        goal_for(grounding)


def test_an_unknown_noun_grounds_to_nothing(grocery_kb):
    grounding = ground(classify("please give me a unicorn"), grocery_kb)
    assert grounding.unknown_noun and grounding.candidates == ()
    assert grounding.unknown_nouns == ("unicorn",) and "unicorn" in grounding.reason
    with pytest.raises(GroundingError, match="unicorn"):
        goal_for(grounding)


def test_synonyms_and_word_matches(grocery_kb):
    crisps = ground(classify("give me the crisps"), grocery_kb)
    assert [c.cls for c in crisps.candidates] == ["ChipsTube"]
    milk = ground(classify("hand me the milk"), grocery_kb)
    assert goal_for(milk) == f"(on {grocery_kb.individuals('MilkCarton')[0]} {grocery_kb.with_role('home')[0]})"
    tea = ground(classify("please pass me a cup of tea"), grocery_kb)
    assert tea.unknown_nouns == ("cup",) and {c.cls for c in tea.candidates} == {"TeaBox"}


def test_a_can_of_soda_is_a_soda_can(grocery_kb):
    result = classify("please fetch me a can of soda")
    assert result.clues.nouns == ("can", "soda") and result.clues.of_phrases == (("can", "soda"),)
    grounding = ground(result, grocery_kb)
    assert {c.cls for c in grounding.candidates} == {"SodaCan"} and not grounding.ambiguous
    assert goal_for(grounding) == f"(on {grocery_kb.individuals('SodaCan')[0]} {grocery_kb.with_role('home')[0]})"


def test_a_furniture_noun_is_the_place(grocery_kb):
    storage = grocery_kb.with_role("storage")[0]
    grounding = ground(classify("put the mug on the storage"), grocery_kb)
    assert grounding.place == storage and goal_for(grounding) == f"(on mug_1 {storage})"
    shelves = ground(classify("put the mug on the shelf"), grocery_kb)
    assert shelves.place is None and shelves.ambiguous
    assert {c.instance for c in shelves.place_candidates} == set(grocery_kb.individuals("Shelf"))


def test_support_moves_no_object(grocery_kb):
    grounding = ground(classify("could you help me stand up"), grocery_kb)
    assert grounding.candidates == ()
    with pytest.raises(GroundingError, match="moves no object"):
        goal_for(grounding)


def test_a_renamed_scene_grounds_through_its_own_kb(renamed_kb):
    home = renamed_kb.with_role("home")
    assert len(home) == 1
    yogurt = ground(classify("please bring me the yogurt"), renamed_kb)  # a class the scene declares
    assert goal_for(yogurt) == f"(on {renamed_kb.individuals('Yogurt')[0]} {home[0]})"
    can = ground(classify("give me a can"), renamed_kb)  # the scene's only can
    assert goal_for(can) == f"(on {renamed_kb.individuals('Can')[0]} {home[0]})"
    till = ground(classify("bring the tea box to the till"), renamed_kb)  # "till": a synonym of counter
    assert till.place == home[0] and till.instance == renamed_kb.individuals("TeaBox")[0]


def test_a_label_of_the_ontology_names_its_class():
    """A KB built by hand (no scene): an ``rdfs:label`` added to its ontology is matched too."""
    from rdflib import Literal
    from rdflib.namespace import RDFS

    from kb import KnowledgeBase
    from core.geometry import Pose

    kb = KnowledgeBase(loader="rdflib")
    try:
        kb.add_furniture("bench_7", "Table", pose=Pose.from_xyz_yaw(0, 0, 0, 0), size=(0.6, 1.0, 0.7), levels=[0.7],
                         roles=["home"])
        kb.add_item("thing_3", "Sponge", size=(0.1, 0.07, 0.03), believed_at="bench_7")
        kb.ontology.graph.add((kb.ontology.iri("Sponge"), RDFS.label, Literal("scrubber")))
        grounding = ground(classify("please bring me a scrubber"), kb)
        assert goal_for(grounding) == "(on thing_3 bench_7)"
        assert "scrubber" in grounding.candidates[0].why
    finally:
        kb.close()
