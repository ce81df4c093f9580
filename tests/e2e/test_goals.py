"""Goals with priorities end to end (paper IV.D.1): orders outrank replenishment."""

from __future__ import annotations


def _goal_sequence(report) -> list[str]:
    """The goal each executed action served, with consecutive repeats collapsed."""
    sequence: list[str] = []
    for action in report.actions:
        if not sequence or sequence[-1] != action.goal:
            sequence.append(action.goal)
    return sequence


def _post_once_after_first_action(engine, goal: str) -> list:
    """Hook the engine so ``goal`` is posted right after the first action; returns the
    list that receives the posted Goal."""
    posted: list = []

    def post(record) -> None:
        if not posted:
            posted.append(engine.post_goal(goal))

    engine.action_hooks.append(post)
    return posted


def test_idle_robot_restocks_the_display_and_an_order_placed_meanwhile_is_served_first(engine_factory):
    engine = engine_factory("grocery")
    restock = [g for g in engine.manager.check_replenishment() if g.cls == "MilkCarton"]
    assert restock, "the display lacks milk, the storage has it: the rule posts a restock goal"
    for other in [entry for entry in engine.manager.queue if entry.goal is not restock[0]]:
        engine.manager.queue.remove(other)  # keep the run short: one restock goal
    ordered = _post_once_after_first_action(engine, "(on coffee_can_1 counter_1)")
    report = engine.run(until_idle=False)

    restock_formula, order_formula = restock[0].formula, ordered[0].formula
    assert _goal_sequence(report) == [restock_formula, order_formula, restock_formula]
    assert report.all_achieved, report.summary_text()  # the order (requested) and the restock (extra)
    assert [g["requested"] for g in report.goals] == [True, False]
    assert engine.kb.ask("on_physical", "milk_carton_1", "display_1") == [{}]
    assert engine.kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]
    statuses = {goal["formula"]: goal for goal in report.goals}
    assert statuses[restock_formula]["preempted"] >= 1


def test_an_order_placed_during_another_order_waits_behind_it(engine_factory):
    engine = engine_factory("grocery")
    first = engine.post_goal("(on coffee_can_1 counter_1)")
    second = _post_once_after_first_action(engine, "(on cookie_box_1 counter_1)")
    report = engine.run(until_idle=False)
    assert _goal_sequence(report) == [first.formula, second[0].formula]
    assert report.success, report.summary_text()


def test_the_store_demo_serves_both_orders_and_then_restocks_the_display(engine_factory):
    """``knowplan demo grocery``: an order, restocking when idle, a second order placed
    during restocking served first; afterwards every restock goal is achieved, so the empty
    hand left each release free of the item it put down (the base was never blocked by it)."""
    from knowplan.scenarios import run_demo

    engine = engine_factory("grocery")
    report = run_demo(engine, printer=lambda line: None)
    assert report.all_achieved, report.summary_text()  # what `knowplan demo` exits 0 on
    kinds = [(goal["kind"], goal["status"]) for goal in report.goals]
    assert ("order", "ACHIEVED") in kinds and kinds.count(("order", "ACHIEVED")) == 2
    assert any(kind == "replenish" for kind, _ in kinds)
    assert all(status == "ACHIEVED" for _, status in kinds), kinds
    assert engine.kb.ask("on_physical", "cookie_box_1", "counter_1") == [{}]
    assert not [a for a in report.actions if a.cause == "BASE_BLOCKED"]
