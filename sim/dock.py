"""Docking stations (seed 001): a panel on the floor with charging contacts and a fiducial marker.

A furniture whose class descends from ``Dock`` (ontology) is built as a solid panel (``sim.furniture``)
and gets two more bodies on its front face (local +x): the charging contacts, a thin static
strip at the height of the robot's chassis whose contact with the robot the simulator reports
(``charging_contact``), and a visual-only plate with its ArUco marker (``sim.fiducial``). Its
``marker`` block is required (``sim.scene.power.dock_problems``: a dock without one is refused with
``DockConfigError``): the robot servoes to the dock from the camera's view of that marker.

The base moves by velocity commands here (``drive_base``), kinematically like
``sim.execution.follow_base_path``, stopping at the first contact; the battery is drained by
the distance driven and charged while the contacts touch (``charge``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pybullet as p
from core.geometry import Pose
from core.status import ExecutionStatus
from sim.scene.power import CONTACTS_DEPTH_M, CONTACTS_HEIGHT_M, CONTACTS_WIDTH_M, CONTACTS_Z_M, DOCK_KIND, contacts_name  # noqa: F401

if TYPE_CHECKING:
    from sim.scene import Furniture

#: a contact point closer than this counts as touching (m; PyBullet also reports near misses)
TOUCH_M = 0.0005
#: the robot's contact plate: contact points this far ahead of the base centre (m) or more
ROBOT_PLATE_X_M = 0.2
#: physics steps per control period of ``drive_base`` are counted from the world's time step
MAX_SPEED_M_S = 0.5
MAX_TURN_RAD_S = 1.5


def build_dock(world, furniture: "Furniture") -> int:
    """The contacts body and the marker plate of a dock; returns the contacts' body."""
    from sim import fiducial

    world_from_dock = furniture.world_from_furniture()
    depth = furniture.size[0]
    centre = world_from_dock.compose(Pose((depth / 2 + CONTACTS_DEPTH_M / 2, 0.0, CONTACTS_Z_M)))
    half = [CONTACTS_DEPTH_M / 2, CONTACTS_WIDTH_M / 2, CONTACTS_HEIGHT_M / 2]
    collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=world.client)
    visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=[0.8, 0.65, 0.2, 1.0],
                                 physicsClientId=world.client)
    contacts = p.createMultiBody(0, collision, visual, list(centre.position), list(centre.orientation),
                                 physicsClientId=world.client)
    marker = furniture.marker
    plate = world_from_dock.compose(Pose((depth / 2 + 0.002, marker.offset, marker.height)))
    fiducial.marker_plate(world.client, plate, fiducial.plate_side(marker.size, marker.dictionary),
                          fiducial.marker_texture(marker.id, marker.dictionary))
    return contacts


# ------------------------------------------------------------------ the robot at the dock
def _touching(world, other: int | None = None) -> list[tuple]:
    points = p.getContactPoints(bodyA=world.robot.body, physicsClientId=world.client) if other is None else \
        p.getContactPoints(bodyA=world.robot.body, bodyB=other, physicsClientId=world.client)
    return [c for c in points if c[8] <= TOUCH_M]


def charging_contact(world) -> str | None:
    """The dock whose charging contacts touch the robot's contact plate (its front face), or None.

    What the simulator's contact points say, as a contact switch on the robot would."""
    base = world.robot.base_pose().inverse()
    for dock, body in world.dock_contacts.items():
        for contact in _touching(world, body):
            if base.transform_point(contact[5])[0] >= ROBOT_PLATE_X_M:
                return dock
    return None


@dataclass(frozen=True)
class DriveResult:
    """What a velocity command did (``tmi.interfaces.ExecutionReport``)."""

    status: ExecutionStatus
    contacts: tuple[str, ...] = ()
    duration_s: float = 0.0
    message: str = ""
    details: dict | None = None


def drive_base(world, velocity, duration_s: float) -> DriveResult:
    """Drive the base at ``velocity`` = (vx, vy, wz) in its own frame (m/s, rad/s, clipped to
    ``MAX_SPEED_M_S`` / ``MAX_TURN_RAD_S``) for ``duration_s`` simulated seconds, one physics step at
    a time; stops at the first contact of the robot with anything (COLLISION, naming it)."""
    robot = world.robot
    if not robot.base_joints:
        return DriveResult(ExecutionStatus.INVALID, message=f"{robot.model} has a fixed base")
    if world.battery is not None and world.battery.ran_flat:
        return DriveResult(ExecutionStatus.INVALID, message="the battery is flat")
    vx, vy, wz = (float(v) for v in velocity)
    speed = math.hypot(vx, vy)
    if speed > MAX_SPEED_M_S:
        vx, vy = vx * MAX_SPEED_M_S / speed, vy * MAX_SPEED_M_S / speed
    wz = float(np.clip(wz, -MAX_TURN_RAD_S, MAX_TURN_RAD_S))
    dt = world.time_step
    steps = max(1, int(round(duration_s / dt)))
    start = world.time
    for _ in range(steps):
        x, y, yaw = robot.base_configuration()
        dx = (vx * math.cos(yaw) - vy * math.sin(yaw)) * dt
        dy = (vx * math.sin(yaw) + vy * math.cos(yaw)) * dt
        robot.set_base_pose(x + dx, y + dy, yaw + wz * dt)
        world.note_base_travel(math.hypot(dx, dy))
        world.step(1)
        hits = sorted({world.name_of(c[2]) for c in _touching(world)})
        if hits:
            return DriveResult(ExecutionStatus.COLLISION, tuple(hits), world.time - start,
                               f"base stopped on contact with {', '.join(hits)}")
    return DriveResult(ExecutionStatus.SUCCEEDED, duration_s=world.time - start)


def charge(world, until_fraction: float, max_s: float) -> float:
    """Charge while the contacts touch, up to ``until_fraction`` of the capacity or for ``max_s``
    simulated seconds at most; returns the level (Wh). Charging happens as the world steps
    (``SimWorld.step``)."""
    battery = world.battery
    if battery is None or charging_contact(world) is None:
        return 0.0 if battery is None else battery.level_wh
    until_wh = min(float(until_fraction), 1.0) * battery.capacity_wh
    if battery.level_wh >= until_wh:
        return battery.level_wh
    world.charging = True
    try:
        # the robot stands still against the contacts and nothing else moves: after one simulated
        # second of physics (anything still settling comes to rest) the clock runs on without
        # stepping physics, in steps of one second, so an hour's charge costs no physics steps
        world.step(max(1, int(round(1.0 / world.time_step))))
        elapsed = 1.0
        while battery.level_wh < until_wh and elapsed < max_s:
            needed = (until_wh - battery.level_wh) / max(battery.spec.charge_wh_per_s - battery.spec.idle_wh_per_s, 1e-9)
            seconds = min(max(needed, world.time_step), max_s - elapsed)
            world.advance_clock(seconds)
            elapsed += seconds
    finally:
        world.charging = False
    return battery.level_wh
