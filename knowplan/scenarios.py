"""The store service of the paper's demonstration (section IV.D), as ``knowplan demo``.

A customer orders a coffee can at the counter; when the robot is idle it restocks the
display from the storage; an order placed during replenishment is served first, and
replenishment resumes after it.
"""

from __future__ import annotations

from typing import Callable

from knowplan.engine import Engine
from knowplan.report import ExecutionReport

TABLETOP_TARGET_CLASS = "CoffeeCan"


def run_demo(engine: Engine, printer: Callable[[str], None] = print) -> ExecutionReport:
    """Run the scene's demo scenario; every action's annotation is printed as it runs."""
    if engine.domain == "tabletop":
        return _tabletop(engine, printer)
    return _store(engine, printer)


def _store(engine: Engine, printer) -> ExecutionReport:
    printer("customer: one coffee can, please")
    engine.order("CoffeeCan", to=engine.home)
    order_placed = []

    def order_during_replenishment(record) -> None:
        current = engine.manager.current
        if not order_placed and current is not None and current.goal.kind == "replenish":
            order_placed.append(True)
            printer("customer (while the robot restocks): one cookie box, please")
            engine.order("CookieBox", to=engine.home)

    engine.action_hooks.append(order_during_replenishment)
    return engine.run(until_idle=True)


def _tabletop(engine: Engine, printer) -> ExecutionReport:
    target = _tabletop_target(engine)
    printer(f"retrieve {target} from the clutter into the basket")
    engine.post_goal(f"(on {target} {engine.home})")
    return engine.run(until_idle=False)


def _tabletop_target(engine: Engine) -> str:
    items = [item.id for item in engine.scene.items if item.cls == TABLETOP_TARGET_CLASS]
    return items[0] if items else engine.scene.items[-1].id
