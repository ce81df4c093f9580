"""Goal input checked before any planner sees it: text, depth, names, argument types, contradictions."""

from __future__ import annotations

import re

import pytest

from core.errors import DomainError, KnowplanError, PlanNotFound
from planners.goal_check import MAX_GOAL_CHARS, MAX_GOAL_DEPTH, contradiction, parse_goal
from planners.task import SymbolicState, TaskPlanner, load_domain

OBJECTS = {"box_a": "item", "box_b": "item", "shelf_x": "place", "table_y": "place", "bot": "robot"}


@pytest.fixture(scope="module", params=["fulfillment", "tabletop"])
def domain(request):
    return load_domain(request.param)


def test_a_nested_goal_within_the_limit_parses_into_its_atoms(domain):
    goal = "(and " * MAX_GOAL_DEPTH + "(on box_a shelf_x) (holding box_b)" + ")" * MAX_GOAL_DEPTH
    assert parse_goal(goal, domain, OBJECTS) == [("on", "box_a", "shelf_x"), ("holding", "box_b")]


def test_a_goal_nested_5000_deep_is_refused_naming_the_limit(domain):
    goal = "(and " * 5000 + "(on box_a shelf_x)" + ")" * 5000
    with pytest.raises(DomainError, match=f"nested deeper than {MAX_GOAL_DEPTH}") as raised:
        parse_goal(goal, domain, OBJECTS)
    assert len(str(raised.value)) < 300  # the goal is quoted cut, not whole


@pytest.mark.parametrize(("goal", "message"), [
    ("(on shelf_x table_y)", r"\(on shelf_x table_y\): argument 1 of on must be an item, shelf_x is a place"),
    ("(on box_a box_b)", r"\(on box_a box_b\): argument 2 of on must be a place, box_b is an item"),
    ("(holding bot)", r"\(holding bot\): argument 1 of holding must be an item, bot is a robot"),
    ("(hand_empty box_a)", r"argument 1 of hand_empty must be a robot, box_a is an item"),
])
def test_an_argument_of_the_wrong_type_is_named_with_the_type_expected(domain, goal, message):
    with pytest.raises(DomainError, match=message):
        parse_goal(goal, domain, OBJECTS)


@pytest.mark.parametrize(("goal", "message"), [
    (123, "goal: expected a PDDL formula string .*got int 123"),
    (None, "goal: expected a PDDL formula string .*got NoneType None"),
    (b"(on box_a shelf_x)", "goal: expected a PDDL formula string .*got bytes"),
    ("", "goal: expected a PDDL formula"),
    ("   \n\t", "goal: expected a PDDL formula"),
    ("(and)", "has no atoms"),
    ("(on box_a \udc80)", "not valid text"),
    ("(on box_a shelf_x" + " " * MAX_GOAL_CHARS + ")", f"characters long; expected at most {MAX_GOAL_CHARS}"),
    ("(on box_a shelf_x) (on box_b shelf_x)", "unexpected text after the formula"),
    ("(and (on box_a shelf_x)", "unbalanced parentheses"),
    ("(on box_z shelf_x)", "unknown object 'box_z'"),
    ("(under box_a shelf_x)", "unknown predicate 'under'"),
])
def test_bad_goal_text_is_a_domain_error_saying_what_was_expected(domain, goal, message):
    with pytest.raises(DomainError, match=message) as raised:
        parse_goal(goal, domain, OBJECTS)
    assert len(str(raised.value)) < 400
    str(raised.value).encode("utf-8")  # the message itself prints (no lone surrogate in it)


def test_a_one_megabyte_goal_is_refused_before_tokenizing(domain):
    goal = "(and " + "(on box_a shelf_x) " * 55_000 + ")"
    assert len(goal) > 1_000_000
    with pytest.raises(DomainError, match="characters long"):
        parse_goal(goal, domain, OBJECTS)


@pytest.mark.parametrize(("goal", "conflict"), [
    ("(and (on box_a shelf_x) (on box_a table_y))", "on box_a has one value at a time"),
    ("(and (holding box_a) (on box_a shelf_x))", r"\(holding box_a\) and \(on box_a shelf_x\) cannot hold together"),
    ("(and (holding box_a) (holding box_b))", "holding has one value at a time"),
])
def test_contradictory_goals_are_found_from_the_domain_invariants(domain, goal, conflict):
    found = contradiction(parse_goal(goal, domain, OBJECTS), domain)
    assert found is not None and re.search(conflict, found), found


@pytest.mark.parametrize("goal", [
    "(and (on box_a shelf_x) (on box_b shelf_x))",  # two items on one place
    "(and (on box_a shelf_x) (on box_a shelf_x))",  # the same atom twice
    "(and (holding box_a) (on box_b shelf_x))",
])
def test_consistent_goals_have_no_contradiction(domain, goal):
    assert contradiction(parse_goal(goal, domain, OBJECTS), domain) is None


def test_the_planner_refuses_a_contradictory_goal_as_unsolvable_before_solving():
    planner = TaskPlanner("fulfillment", engine="pyperplan")
    state = SymbolicState(dict(OBJECTS))
    state.add("robot_at", "bot", "shelf_x")
    state.add("hand_empty", "bot")
    state.add("on", "box_a", "shelf_x")
    state.add("located", "box_a", "shelf_x")
    state.add("can_approach", "table_y")
    state.add("approach_open", "table_y")
    state.add("has_space", "table_y")
    with pytest.raises(PlanNotFound, match="contradictory goal") as raised:
        planner.plan(state, "(and (on box_a shelf_x) (on box_a table_y))")
    assert raised.value.status == "UNSOLVABLE"
    with pytest.raises(KnowplanError):  # not a unified-planning type error
        planner.plan(state, "(on shelf_x table_y)")
