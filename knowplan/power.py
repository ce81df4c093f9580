"""Wiring the battery and the docks of a scene into the KB and the Task Manager (seed 001).

``wire_power(engine)`` tells the KB what the scene says a priori (each dock's marker, the
battery's capacity, threshold and drains), tells the battery's level as a timestamped fact
``battery_level(Robot, Wh, Time)`` now and after every action (the simulator's battery is the
robot's own gauge), retracts ``docked(Robot, Dock)`` once the charging contacts no longer touch,
and installs the recharge rule (``planners.recharge``) on the Task Manager. A scene with no
battery and no dock is left exactly as it was.
"""

from __future__ import annotations

from typing import Any

from planners.recharge import POWER_PREDICATES, RechargeParams, RechargeRule
from tmi.actions.dock import DOCK_MARKER, DOCKED

__all__ = ["PowerWiring", "wire_power"]


class PowerWiring:
    """The battery facts of one engine, kept current after every action."""

    def __init__(self, engine: Any, rule: RechargeRule | None):
        self.engine, self.rule = engine, rule
        self.robot = engine.scene.robot.id

    def tell_level(self, _record: Any = None) -> None:
        kb, world = self.engine.kb, self.engine.world
        if world.battery is not None:
            kb.retract("battery_level", self.robot, "L", "T")
            kb.tell("battery_level", self.robot, float(world.battery.level_wh), float(world.time))
        if world.charging_contact() is None:
            kb.retract(DOCKED, self.robot, "D")


def wire_power(engine: Any, params: RechargeParams | None = None) -> PowerWiring | None:
    """Tell the scene's docks and battery to the KB and keep the level told; None when it has neither."""
    scene, kb, world = engine.scene, engine.kb, engine.world
    docks = [f for f in scene.furniture if f.marker is not None]
    if not docks and world.battery is None:
        return None
    kb.declare_told(DOCK_MARKER, 6)
    for name, arity in POWER_PREDICATES.items():
        kb.declare_told(name, arity)
    for dock in docks:
        m = dock.marker
        kb.tell(DOCK_MARKER, dock.id, int(m.id), float(m.size), float(m.offset), float(m.height), m.dictionary)
    rule = None
    robot = scene.robot.id
    if world.battery is not None:
        spec = world.battery.spec
        kb.tell("battery_capacity", robot, float(spec.capacity_wh))
        kb.tell("recharge_below", robot, float(spec.recharge_below_wh))
        kb.tell("battery_drain", robot, float(spec.drain_wh_per_m), float(spec.drain_wh_per_arm_s),
                float(spec.idle_wh_per_s))
        rule = RechargeRule(kb, robot, params)
        engine.manager.rules.append(rule)
    wiring = PowerWiring(engine, rule)
    wiring.tell_level()
    engine.action_hooks.append(wiring.tell_level)
    return wiring
