"""Docking trials, shared by ``benchmarks/docking.py`` and ``tests/tmi/test_dock.py``: where a trial
starts (a ray off the dock's normal) and what counts as docked (the simulator's contact)."""

from __future__ import annotations

import math

import numpy as np

from planners.actions import Action


def start_at_entry(engine, dock_id: str, angle_deg: float, distance_m: float, heading_rad: float = 0.0) -> None:
    """Put the base ``distance_m`` from the dock's face on a ray ``angle_deg`` off its normal (the
    entry angle), facing the dock plus ``heading_rad``; the KB is told the base pose (odometry).
    The dock's pose is the scene file's: this is the experimenter placing the robot."""
    dock = engine.scene.furniture_by_id(dock_id)
    front = dock.world_from_furniture()
    a = math.radians(angle_deg)
    x, y, _ = front.transform_point((dock.size[0] / 2 + distance_m * math.cos(a), distance_m * math.sin(a), 0.0))
    engine.world.robot.set_base_pose(x, y, front.yaw + math.pi - a + heading_rad)
    engine.kb.set_robot_base(engine.world.robot.base_pose(), engine.world.time)


def docking_trial(engine, robot: str, dock_id: str, rng: np.random.Generator, *, max_distance_m: float = 3.0,
                  min_distance_m: float = 0.8, max_angle_deg: float = 60.0) -> dict:
    """One seeded start (distance, entry angle, random heading), one Dock action; docked only when
    the simulator's contact with the charging contacts says so. Battery full: no charging time."""
    distance = float(rng.uniform(min_distance_m, max_distance_m))
    angle = float(rng.uniform(-max_angle_deg, max_angle_deg))
    heading = float(rng.uniform(-math.pi, math.pi))
    world = engine.world
    if world.battery is not None:
        world.battery.level_wh = world.battery.capacity_wh
    start_at_entry(engine, dock_id, angle, distance, heading)
    began = world.time
    outcome = engine.tmi.execute(Action("Dock", (robot, dock_id)))
    docked = bool(outcome.success and world.charging_contact() == dock_id)
    return {"distance_m": distance, "entry_deg": angle, "heading_rad": heading, "success": docked,
            "sim_s": world.time - began, "cause": outcome.cause.name if outcome.cause else None,
            "message": outcome.message}
