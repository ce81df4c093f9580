"""The Dock action: visual servoing from the dock's ArUco marker to its charging contacts, with the
real simulator, camera rendering, OpenCV detector and Task Manager (issue 29, part 2)."""

from __future__ import annotations

import pytest

from evaluation.docking import start_at_entry
from knowplan.engine import Engine
from planners.actions import Action, Cause

ROBOT, DOCK = "robot_1", "dock_1"


def test_docks_from_a_40_degree_entry_angle_and_charges():
    with Engine("docking", seed=0) as engine:
        world = engine.world
        start_at_entry(engine, DOCK, 40.0, 1.6, heading_rad=0.3)
        world.battery.level_wh = 40.0
        refused = engine.tmi.execute(Action("Dock", (ROBOT, "counter_1")))  # no marker: not a dock
        assert not refused.success and refused.cause is Cause.NOT_FOUND and "dock_marker" in refused.message
        before = world.time
        outcome = engine.tmi.execute(Action("Dock", (ROBOT, DOCK)))
        assert outcome.success, outcome.message
        assert world.charging_contact() == DOCK            # the simulator's contact says so
        assert world.battery.level_wh >= 0.95 * world.battery.capacity_wh - 1e-6
        assert world.battery.charged_wh > 50.0              # charging raised the level over time
        assert world.time - before > 50.0                  # at 1 Wh/s
        assert engine.kb.holds("docked", ROBOT, DOCK)
        engine.power.tell_level()
        (fact,) = engine.kb.ask("battery_level", ROBOT, "L", "T")
        assert fact["L"] == pytest.approx(world.battery.level_wh) and fact["T"] == pytest.approx(world.time)


def test_a_person_in_the_way_fails_the_docking_and_the_replan_docks():
    """The paper's one mechanical failure: a person stood in the robot's path. Here a box appears
    between the staging point and the contacts before the first Dock and is gone after it."""
    obstacle = {"size": [0.06, 0.4, 0.5], "pose": {"x": 0.33, "y": 0.0, "z": 0.25}}
    with Engine("docking", seed=0, faults={"extra_obstacle": obstacle}) as engine:
        world, seen = engine.world, []

        def person_steps_in(action):
            if action.name == "Dock" and not seen:
                seen.append(world.trigger_extra_obstacle())

        def person_leaves(record):
            if record.name == "Dock" and seen and seen[0] in world.item_ids():
                world.remove_object(seen[0])

        engine.before_action_hooks.append(person_steps_in)
        engine.action_hooks.append(person_leaves)
        engine.post_goal(f"(docked {ROBOT} {DOCK})")
        report = engine.run(until_idle=False)
        assert report.success
        (goal,) = engine.manager.reports
        docks = [o for o in goal.outcomes if o.action.name == "Dock"]
        assert [o.success for o in docks] == [False, True]
        assert docks[0].cause is Cause.BASE_BLOCKED and "obstacle_1" in docks[0].message
        assert goal.replans >= 1 and world.charging_contact() == DOCK
