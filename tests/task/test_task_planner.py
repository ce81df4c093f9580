"""TaskPlanner on hand-built symbolic states: plans, errors, names, engines."""

from __future__ import annotations

import pytest

from core.errors import BackendError, DomainError, PlanNotFound
from planners.task import SymbolicState, TaskPlanner, load_domain, plan_names


def _state(*, located: bool = False, occluders: tuple[str, ...] = ()) -> SymbolicState:
    state = SymbolicState()
    state.add_object("robot_1", "robot")
    for place in ("counter_1", "display_1", "storage_1", "basket_1"):
        state.add_object(place, "place")
        state.add("has_space", place)
        state.add("can_approach", place)
        state.add("approach_open", place)
    state.add("robot_at", "robot_1", "counter_1")
    state.add("hand_empty", "robot_1")
    for item in ("coffee_can_1",) + occluders:
        state.add_object(item, "item")
        state.add("approach_open", item)
    if located:
        state.add("on", "coffee_can_1", "display_1")
        state.add("located", "coffee_can_1", "display_1")
        state.add("can_approach", "coffee_can_1")
    else:
        state.add("candidate", "coffee_can_1", "display_1")
    chain = list(occluders)
    state.add("next_in_way", chain[0] if chain else "coffee_can_1", "coffee_can_1")
    for before, after in zip(chain, chain[1:] + ["coffee_can_1"]):
        state.add("then_in_way", before, after, "coffee_can_1")
    for occluder in occluders:
        state.add("on", occluder, "display_1")
        state.add("located", occluder, "display_1")
        state.add("can_approach", occluder)
        state.add("next_in_way", occluder, occluder)
    return state


def test_fulfillment_plan_is_figure_17a(planner):
    plan = planner.plan(_state(), "(on coffee_can_1 counter_1)")
    assert plan_names(plan) == ["MoveBase", "FindObj", "MoveBase", "PickObject", "MoveBase", "ReleaseObject"]
    assert str(plan.actions[1]) == "FindObj(robot_1, coffee_can_1, display_1)"
    assert plan.actions[1].annotation == "I am looking for coffee_can_1 on display_1"
    assert plan.engine == planner.engine and plan.planning_time > 0


def test_two_occluders_are_relocated_before_the_pick(planner):
    plan = planner.plan(_state(located=True, occluders=("cookie_box_2", "cookie_box_3")), "(holding coffee_can_1)")
    names = [str(a) for a in plan.actions]
    asides = [i for i, a in enumerate(names) if a.startswith("ReleaseAside")]
    assert len(asides) == 2 and asides[-1] < names.index("PickObject(robot_1, coffee_can_1, display_1)")


def test_tabletop_clears_into_basket(engine):
    state = _state(located=True, occluders=("cookie_box_2",))
    state.facts = {f for f in state.facts if f[0] != "robot_at"} | {("robot_at", "robot_1", "display_1")}
    state.add("clear_into", "display_1", "basket_1")
    plan = TaskPlanner("tabletop", engine=engine).plan(state, "(holding coffee_can_1)")
    assert [str(a) for a in plan.actions] == [
        "PickObject(robot_1, cookie_box_2, display_1)",
        "ReleaseAside(robot_1, cookie_box_2, display_1, basket_1, coffee_can_1, coffee_can_1)",
        "PickObject(robot_1, coffee_can_1, display_1)",
    ]


def test_goal_already_true_gives_empty_plan(planner):
    assert planner.plan(_state(located=True), "(on coffee_can_1 display_1)").actions == []


def test_no_plan_raises_plan_not_found_with_status(planner):
    state = _state()
    state.facts.discard(("candidate", "coffee_can_1", "display_1"))
    with pytest.raises(PlanNotFound) as error:
        planner.plan(state, "(on coffee_can_1 counter_1)")
    assert error.value.status in {"UNSOLVABLE_PROVEN", "UNSOLVABLE_INCOMPLETELY"}


@pytest.mark.parametrize(
    "goal, named",
    [
        ("(on coffee_can_9 counter_1)", "'coffee_can_9'"),
        ("(levitating coffee_can_1)", "'levitating'"),
        ("(and (on coffee_can_1 counter_1) (on coffee_can_1))", "takes 2 arguments"),
        ("(on coffee_can_1 counter_1", "expected an atom"),
        ("(and (on coffee_can_1 counter_1)", "unbalanced"),
        ("(on coffee_can_1 counter_1)) (:init (holding x)", "unexpected text"),
    ],
)
def test_bad_goals_name_the_problem(planner, goal, named):
    with pytest.raises(DomainError, match=named):
        planner.plan(_state(), goal)


def test_unknown_predicate_lists_known_ones(planner):
    with pytest.raises(DomainError, match="known: .*candidate.*robot_at"):
        planner.plan(_state(), "(levitating coffee_can_1)")


@pytest.mark.parametrize("name", ["Coffee", "can) (:goal (x", "1can", "can;drop", ""])
def test_pddl_injection_through_a_name_is_rejected(name):
    state = SymbolicState()
    with pytest.raises(DomainError, match="PDDL symbol"):
        state.add_object(name, "item")


def test_injection_through_a_fact_is_rejected(planner):
    state = _state()
    state.objects["x)) (:init"] = "item"
    with pytest.raises(DomainError, match="x\\)\\) \\(:init"):
        planner.plan(state, "(on coffee_can_1 counter_1)")


def test_unknown_engine_lists_installed():
    with pytest.raises(BackendError, match="installed: .*fast-downward.*pyperplan"):
        TaskPlanner(engine="no-such-planner")


def test_bad_domain_file_names_file_and_line(tmp_path):
    bad = tmp_path / "domain.pddl"
    bad.write_text("(define (domain broken)\n  (:requirements :strips)\n  (:action a :parameters (?x) :precondition (and (p ?x)\n")
    with pytest.raises(DomainError, match=f"{bad}"):
        load_domain(bad)


def test_unknown_domain_lists_known():
    with pytest.raises(DomainError, match="known: fulfillment, tabletop"):
        load_domain("kitchen")


def test_annotations_cover_every_action():
    domain = load_domain("fulfillment")
    assert {n["action"] for n in domain.annotations.values()} == {"MoveBase", "FindObj", "PickObject", "ReleaseObject", "ReleaseAside", "Dock"}
    assert all(n["say"] for n in domain.annotations.values())


def test_pruning_keeps_the_item_the_base_stands_at(planner):
    """The base close to an item that is no longer located must still be able to leave it."""
    from planners.task import SymbolicState

    state = SymbolicState()
    state.add_object("robot_1", "robot")
    for place in ("counter_1", "display_1"):
        state.add_object(place, "place")
        state.add("can_approach", place)
        state.add("approach_open", place)
    state.add_object("soup_can_1", "item")
    state.add("robot_at", "robot_1", "soup_can_1")
    state.add("hand_empty", "robot_1")
    plan = planner.plan(state, "(robot_at robot_1 counter_1)")
    assert [str(a) for a in plan.actions] == ["MoveBase(robot_1, soup_can_1, counter_1)"]
