"""Scene ids that equal PDDL names: planning keeps working.

Objects are called like the domain's own types, predicates and actions and like PDDL
keywords; the plans must name exactly those ids (``planners.symbols`` maps them to
``obj_<id>`` inside the unified-planning problem only).
"""

from __future__ import annotations

import pytest

from core.errors import DomainError
from core.geometry import Pose
from planners.actions import Action
from planners.reactions.reactor import Reactor
from planners.reactions.table import load_recovery
from planners.state import start_target, symbolic_state
from planners.symbols import OBJECT_PREFIX, domain_names, from_symbol, to_symbol
from planners.task import SymbolicState, TaskPlanner, annotated, load_domain, merge_moves, relevant_part

from .conftest import make_kb

DOMAINS = ["fulfillment", "tabletop"]
KEYWORDS = ["and", "not", "or", "either", "object", "objects", "define", "domain", "problem", "forall", "exists"]


def _reserved(domain: str) -> list[str]:
    """Every name the domain defines (lower-cased, as scene ids are) and some PDDL keywords."""
    return sorted({n.lower() for n in domain_names(load_domain(domain).problem)} | set(KEYWORDS))


@pytest.fixture(params=DOMAINS)
def domain(request) -> str:
    return request.param


@pytest.fixture
def planners(domain, engine) -> dict[bool, TaskPlanner]:
    """The domain's planner with and without pruning (unpruned, every id reaches UP)."""
    return {prune: TaskPlanner(domain, engine=engine, prune=prune, time_limit=20.0) for prune in (True, False)}


def _state(domain: str) -> SymbolicState:
    """Robot ``robot`` between furniture ``place`` and ``target``; ``item`` on ``place`` behind
    ``on`` and ``holding``; every other reserved name is a clear item on ``place`` too."""
    state = SymbolicState()
    state.add_object("robot", "robot")
    for place in ("place", "target"):
        state.add_object(place, "place")
        state.add("can_approach", place)
        state.add("approach_open", place)
        state.add("has_space", place)
    state.add("hand_empty", "robot")
    if domain == "fulfillment":  # in the aisle: the state's start target, as planners.state adds it
        state.add_object("robot_start", "target")
        state.add("robot_at", "robot", "robot_start")
    else:  # a fixed base at both furniture, clearing the table into ``target``
        state.add("robot_at", "robot", "place")
        state.add("robot_at", "robot", "target")
        state.add("clear_into", "place", "target")
    others = [n for n in _reserved(domain) if n not in ("robot", "place", "target", "item")]
    for item in ["item"] + others:
        state.add_object(item, "item")
        state.add("on", item, "place")
        state.add("located", item, "place")
        state.add("can_approach", item)
        state.add("approach_open", item)
        state.add("release_from", item, "place")
        if item != "item":
            state.add("next_in_way", item, item)
    state.add("next_in_way", "on", "item")
    state.add("then_in_way", "on", "holding", "item")
    state.add("then_in_way", "holding", "item", "item")
    return state


def test_the_reserved_names_cover_types_predicates_actions_and_keywords():
    names = _reserved("fulfillment")
    assert {"item", "place", "robot", "target", "on", "holding", "movebase", "candidate", "and", "not"} <= set(names)


@pytest.mark.parametrize("prune", [True, False])
def test_objects_named_like_the_domain_plan_with_their_ids(domain, planners, prune):
    state = _state(domain)
    plan = planners[prune].plan(state, "(on item target)")
    actions = [str(a) for a in plan.actions]
    assert all(arg in state.objects for a in plan.actions for arg in a.args), actions
    pick = actions.index("PickObject(robot, item, place)")
    asides = [i for i, a in enumerate(actions) if a.startswith("ReleaseAside(robot, on,")
              or a.startswith("ReleaseAside(robot, holding,")]
    assert len(asides) == 2 and max(asides) < pick, actions
    assert actions[-1] == "ReleaseObject(robot, item, target)"
    assert plan.actions[-1].annotation == "I am putting item on target"


def test_the_fulfillment_plan_names_the_ids_exactly():
    state = _state("fulfillment")
    plan = TaskPlanner("fulfillment", engine="fast-downward").plan(state, "(and (on item target) (hand_empty robot))")
    assert [str(a) for a in plan.actions] == [
        "MoveBase(robot, robot_start, on)",
        "PickObject(robot, on, place)",
        "MoveBase(robot, on, holding)",  # sets ``on`` down from close to ``holding`` (release_from)
        "ReleaseAside(robot, on, place, item, holding)",
        "PickObject(robot, holding, place)",
        "MoveBase(robot, holding, item)",
        "ReleaseAside(robot, holding, place, item, item)",
        "PickObject(robot, item, place)",
        "MoveBase(robot, item, target)",
        "ReleaseObject(robot, item, target)",
    ]


def test_the_tabletop_plan_names_the_ids_exactly():
    state = _state("tabletop")
    plan = TaskPlanner("tabletop", engine="fast-downward").plan(state, "(holding item)")
    assert [str(a) for a in plan.actions] == [
        "PickObject(robot, on, place)",
        "ReleaseAside(robot, on, place, target, item, holding)",
        "PickObject(robot, holding, place)",
        "ReleaseAside(robot, holding, place, target, item, item)",
        "PickObject(robot, item, place)",
    ]


@pytest.mark.parametrize("name", ["movebase", "and", "not", "robot_at"])
def test_a_reserved_id_as_the_goal_item_and_in_the_goal_formula(name):
    state = _state("fulfillment")
    plan = TaskPlanner("fulfillment", engine="fast-downward").plan(state, f"(on {name} target)")
    assert [str(a) for a in plan.actions][-1] == f"ReleaseObject(robot, {name}, target)"


def test_goals_are_still_checked_against_the_state_ids():
    planner = TaskPlanner("fulfillment", engine="fast-downward")
    with pytest.raises(DomainError, match="unknown object 'obj_item'"):
        planner.plan(_state("fulfillment"), "(on obj_item target)")  # symbols are not ids
    with pytest.raises(DomainError, match="unknown object 'nowhere'"):
        planner.plan(_state("fulfillment"), "(on item nowhere)")


def test_relevant_part_keeps_the_reserved_ids_a_plan_needs():
    part = relevant_part(_state("fulfillment"), [("on", "item", "target")])
    assert set(part.objects) == {"robot", "robot_start", "place", "target", "item", "on", "holding"}


def test_merged_moves_keep_the_ids_and_their_sentence():
    domain = load_domain("fulfillment")
    move = next(a.name for a in domain.problem.actions if a.name.lower() == "movebase")
    moves = [annotated(domain, move, {"r": "robot", "from": "robot_start", "to": "on"}),
             annotated(domain, move, {"r": "robot", "from": "on", "to": "movebase"})]
    assert merge_moves(moves, domain) == [
        Action("MoveBase", ("robot", "robot_start", "movebase"), "I am moving from robot_start to movebase")]


def test_only_the_up_problem_sees_the_symbols():
    from unified_planning.io import PDDLWriter

    planner = TaskPlanner("fulfillment", engine="fast-downward")
    state = relevant_part(_state("fulfillment"), [("on", "item", "target")])
    problem = planner._problem(state, [("on", "item", "target")])
    assert sorted(o.name for o in problem.all_objects) == sorted(to_symbol(n) for n in state.objects)
    text = PDDLWriter(problem).get_problem()
    assert "(on obj_item obj_target)" in text and " item " not in text
    assert "item" in state.objects and "obj_item" not in state.objects  # the state keeps the ids


@pytest.mark.parametrize("name", ["item", "on", "obj_item", "obj_", "a", "robot_1_start", "x-y"])
def test_symbols_are_a_bijection(name):
    assert from_symbol(to_symbol(name)) == name
    assert to_symbol(name).startswith(OBJECT_PREFIX)


def test_distinct_ids_give_distinct_symbols():
    ids = ["item", "obj_item", "obj_obj_item", "on", "obj_on"]
    assert len({to_symbol(i) for i in ids}) == len(ids)


@pytest.mark.parametrize("symbol", ["item", "obj_", "ob_item"])
def test_a_symbol_without_the_prefix_is_refused(symbol):
    with pytest.raises(DomainError, match="expected a symbol 'obj_<id>'"):
        from_symbol(symbol)


def test_no_pddl_keyword_starts_with_the_prefix():
    from unified_planning.io.pddl_writer import PDDL3_KEYWORDS

    assert not [k for k in PDDL3_KEYWORDS if k.startswith(OBJECT_PREFIX)]


def test_a_domain_naming_something_with_the_prefix_is_refused(tmp_path):
    path = tmp_path / "domain.pddl"
    path.write_text("(define (domain clash) (:requirements :strips :typing) (:types item)\n"
                    "  (:predicates (obj_on ?i - item))\n"
                    "  (:action take :parameters (?i - item) :precondition (obj_on ?i) :effect (not (obj_on ?i))))\n")
    with pytest.raises(DomainError, match=f"{path}.*'obj_on'.*reserved for object symbols"):
        load_domain(path)


@pytest.mark.parametrize("name", ["Item", "item)", "(and", "on item"])
def test_ids_that_are_not_pddl_symbols_are_still_refused(name):
    with pytest.raises(DomainError, match="PDDL symbol"):
        SymbolicState().add_object(name, "item")


def test_an_item_named_like_the_start_target_is_not_the_robot_s_position(planner):
    """The base in the aisle stands at a target of its own name, which no scene id can take
    (scene ids are snake_case, the start target has a hyphen)."""
    kb = make_kb({"coffee_can_1": "display_1"})
    kb.add_item("robot_1_start", "CoffeeCan", size=(0.07, 0.07, 0.12), mass=0.3, believed_at="display_1")
    kb.set_robot_base(Pose.from_xyz_yaw(2.0, 1.5, 0.0, 0.0), 1.0)  # in the aisle, at no furniture
    Reactor(kb, load_recovery(load_domain("fulfillment")))  # declares what the Task Manager tells
    state = symbolic_state(kb, "robot_1")
    assert start_target("robot_1") == "robot_1-start"
    assert ("robot_at", "robot_1", "robot_1-start") in state.facts
    assert state.objects["robot_1_start"] == "item" and state.objects["robot_1-start"] == "target"
    plan = planner.plan(state, "(on robot_1_start counter_1)")
    assert [a.name for a in plan.actions][:2] == ["MoveBase", "FindObj"]
    assert plan.actions[0].args[:2] == ("robot_1", "robot_1-start")
