"""The Task Manager's recharge rule over the real engine (grocery store with a dock): it preempts
restocking, not an order in progress, and a trip the battery cannot finish gets a recharge first."""

from __future__ import annotations

import pytest

from knowplan.engine import Engine
from planners.goals import ORDER_PRIORITY, REPLENISH_PRIORITY, GoalStatus
from planners.recharge import RECHARGE_KIND, RECHARGE_PRIORITY

ROBOT, DOCK = "robot_1", "dock_1"


def _drain_before_first_action(engine: Engine, level_wh: float) -> None:
    """The battery reads ``level_wh`` from the first action on (as if it had worked for hours)."""
    done = []

    def drain(_action):
        if not done:
            engine.world.battery.level_wh = level_wh
            done.append(True)

    engine.before_action_hooks.append(drain)


def test_the_recharge_priority_lies_between_restocking_and_orders():
    assert REPLENISH_PRIORITY < RECHARGE_PRIORITY < ORDER_PRIORITY


def test_a_low_battery_preempts_restocking():
    with Engine("grocery_dock", seed=0) as engine:
        manager = engine.manager
        _drain_before_first_action(engine, 10.0)  # below recharge_below_wh: 12
        manager.run(until_idle=True, max_steps=4)  # restock: a move; recharge: MoveBase, Dock, achieved
        recharge = manager.reports[0]
        assert recharge.goal.kind == RECHARGE_KIND and recharge.status is GoalStatus.ACHIEVED
        assert [a.name for a in recharge.actions] == ["MoveBase", "Dock"]
        waiting = [e for e in manager.queue if e.goal.kind == "replenish"]
        assert waiting and max(e.report.preempted for e in waiting) == 1
        assert engine.world.charging_contact() == DOCK
        assert engine.world.battery.level_wh >= 0.95 * engine.world.battery.capacity_wh - 1e-6


def test_a_low_battery_does_not_preempt_a_running_order():
    with Engine("grocery_dock", seed=0) as engine:
        manager = engine.manager
        engine.order("CoffeeCan")
        _drain_before_first_action(engine, 10.0)
        manager.run(until_idle=False, max_steps=2)
        assert manager.current is not None and manager.current.goal.kind == "order"
        assert manager.current.report.preempted == 0
        (queued,) = [e.goal for e in manager.queue if e.goal.kind == RECHARGE_KIND]
        assert queued.priority == RECHARGE_PRIORITY and queued.formula == f"(docked {ROBOT} {DOCK})"


def test_a_robot_that_would_run_flat_on_an_order_recharges_first():
    """3 Wh is above a threshold of 1 Wh, and below what the order takes (the drive to the display
    and the counter, and the arm: about 4 Wh): the robot docks first (the dock is 1.5 m away)."""
    with Engine("grocery_dock", seed=0) as engine:
        world, rule = engine.world, engine.power.rule
        world.battery.level_wh = 3.0
        engine.kb.retract("recharge_below", ROBOT, "W")
        engine.kb.tell("recharge_below", ROBOT, 1.0)
        engine.power.tell_level()
        goal = engine.order("CoffeeCan")
        assert rule.estimate_wh(goal) > 3.0
        report = engine.run(until_idle=False)
        assert report.success
        kinds = [r.goal.kind for r in engine.manager.reports]
        assert kinds == [RECHARGE_KIND, "order"]
        first = [a.name for a in engine.manager.reports[0].actions]
        assert first == ["MoveBase", "Dock"]
        assert not world.battery.ran_flat
        used = world.battery.capacity_wh * 0.95 - world.battery.level_wh
        assert used > 3.0  # the order alone took more than the battery held before the recharge
        assert engine.kb.ask("battery_level", ROBOT, "L", "T")[0]["L"] == pytest.approx(world.battery.level_wh)
