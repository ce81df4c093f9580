"""Dock (seed 001, autonomous recharging): visual servoing of the base from the camera's view of
the dock's fiducial marker to the charging contacts, then charging.

The plan brings the base near the dock (MoveBase to its front); from there this handler only
uses what the robot senses: the marker's pose in the base frame from each camera image
(``tmi.interfaces.MarkerSensor``), the base's own odometry (``RobotBody.base_pose``) between
images, and the contact switch of its charging plate (``DockingBase.charging_contact``). The
KB gives what is known a priori about the dock: which marker it carries (``dock_marker``) and
where on the map it stands, only to point the camera and turn towards it while searching.
The dock's pose in the simulator is never read.

The servo follows the paper's tasks: search (turn towards where the dock should be, then scan),
approach a staging point on the marker's normal line, align, then drive in along the normal,
correcting sideways, until the contacts touch. Every loop is bounded by control cycles (work),
not seconds. Docking succeeds only when the contact switch says so; then the robot charges.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from core.errors import QueryError
from core.geometry import Pose, wrap_angle
from core.status import ExecutionStatus
from planners.actions import Cause, Outcome

from tmi.actions import steps as st
from tmi.actions.base import ActionHandler
from tmi.context import ActionRun
from tmi.interfaces import DockingBase, MarkerSensor
from tmi.library import ActionSpec

__all__ = ["Dock", "DockParams", "DOCK_MARKER", "DOCKED"]

#: told a priori (knowplan wires the scene in): dock_marker(Dock, Id, Size, Offset, Height, Dictionary)
DOCK_MARKER = "dock_marker"
#: told by this handler when the contacts touch: docked(Robot, Dock)
DOCKED = "docked"


@dataclass(frozen=True)
class DockParams:
    """The servo's tunables, with units in their names."""

    control_period_s: float = 0.2     # one image and one velocity command per period
    max_cycles: int = 250             # the servo's work budget (control cycles)
    max_blind_cycles: int = 6         # cycles driven on odometry alone once the marker was seen
    search_turn_rad: float = 0.6      # scan step when the marker is not where the map says
    max_search_cycles: int = 14
    staging_m: float = 0.75           # base centre's distance from the contacts at the staging point
    plate_x_m: float = 0.25           # the robot's charging plate (front face) ahead of its centre
    press_m: float = 0.03             # the contacts must touch before the plate is this far into them
    aim_beyond_m: float = 0.10        # the final approach aims this much deeper (keeps its speed)
    align_m: float = 0.04             # staging reached: lateral and along-normal tolerance
    align_rad: float = math.radians(3.0)
    approach_speed_m_s: float = 0.4
    final_speed_m_s: float = 0.12
    turn_gain: float = 1.5            # rad/s per rad of heading error
    position_gain: float = 1.2        # m/s per m of position error
    max_push_cycles: int = 15         # cycles past the contacts' expected depth before giving up
    charge_to_fraction: float = 0.95
    max_charge_s: float = 3600.0


@dataclass
class DockLine:
    """The dock as last seen, in the world frame through odometry: the contacts' centre on its face
    (``contact_xy``) and the outward normal of its face (``normal``)."""

    contact_xy: np.ndarray
    normal: np.ndarray
    marker_xyz: np.ndarray

    def goal(self, distance_m: float) -> np.ndarray:
        """(x, y, yaw) of the base centre ``distance_m`` out along the normal, facing the dock."""
        xy = self.contact_xy + self.normal * distance_m
        return np.array([xy[0], xy[1], math.atan2(-self.normal[1], -self.normal[0])])


class Dock(ActionHandler):
    """Servo the base to the dock's charging contacts from its marker, then charge."""

    required = ("robot", "place")
    params = DockParams()

    def _perform(self, spec: ActionSpec, args: dict, run: ActionRun) -> Outcome:
        ctx, dock = self.ctx, args["place"]
        base, sensor = ctx.base_executor, ctx.base_executor
        if not isinstance(base, DockingBase) or not isinstance(sensor, MarkerSensor):
            return run.failed(Cause.MOTION_FAILED, f"Dock: the robot's base ({type(base).__name__}) takes no "
                                                   f"velocity commands or has no marker camera")
        marker = self._marker(dock)
        if marker is None:
            return run.failed(Cause.NOT_FOUND, f"Dock: the KB knows no marker of {dock!r} (dock_marker)")
        began = time.perf_counter()
        outcome = self._servo(base, sensor, dock, marker, run)
        run.add("execution", time.perf_counter() - began)
        st.tell_base(ctx)
        if outcome is not None:
            return outcome
        level = base.charge(until_fraction=self.params.charge_to_fraction, max_s=self.params.max_charge_s)
        ctx.kb.kb.tell(DOCKED, ctx.robot.id, dock)
        return run.ok(f"docked at {dock} and charged to {level:.1f} Wh")

    def _marker(self, dock: str) -> tuple | None:
        try:
            answers = self.ctx.kb.ask(DOCK_MARKER, dock, "Id", "Size", "Offset", "Height", "Dictionary")
        except QueryError:  # dock_marker never declared: no dock was told
            return None
        if not answers:
            return None
        a = answers[0]
        return int(a["Id"]), float(a["Size"]), float(a["Offset"]), float(a["Height"]), str(a["Dictionary"])

    # ------------------------------------------------------------------ the servo
    def _servo(self, base, sensor, dock: str, marker: tuple, run: ActionRun) -> Outcome | None:
        """Search, stage, drive in; None once the contact switch says docked, else the failure."""
        params, robot = self.params, self.ctx.robot
        line, blind, searched, pushed, final = None, 0, 0, 0, False
        for cycle in range(params.max_cycles):
            seen = self._look(sensor, marker, line)
            if seen is not None:
                line, blind = seen, 0
            elif line is None:
                searched += 1
                if searched > params.max_search_cycles:
                    return run.failed(Cause.NOT_FOUND, f"Dock: marker {marker[0]} of {dock} not seen after "
                                                       f"{searched - 1} search turns")
                self._search_turn(base, dock, marker, searched)
                continue
            else:
                blind += 1
                if blind > params.max_blind_cycles and not final:
                    line = None  # the estimate is too old to drive on: look for the marker again
                    continue
            here = _xyyaw(robot.base_pose())
            if not final:
                staging = line.goal(params.staging_m)
                final = _near(here, staging, params.align_m, params.align_rad)
                goal, speed = (staging, params.approach_speed_m_s) if not final else (None, 0.0)
            if final:
                # aim deeper than the contacts, so the speed stays up until they touch
                goal, speed = line.goal(params.plate_x_m - params.press_m - params.aim_beyond_m), params.final_speed_m_s
                pushed += int(np.dot(here[:2] - line.contact_xy, line.normal) < params.plate_x_m - params.press_m)
                if pushed > params.max_push_cycles:
                    return run.failed(Cause.BASE_BLOCKED, f"Dock: drove past the contacts of {dock} without touching")
            result = base.drive_base(_command(here, goal, speed, params), duration_s=params.control_period_s)
            if result.status is ExecutionStatus.COLLISION:
                return self._touched(base, dock, result, run, cycle)
            if result.status is not ExecutionStatus.SUCCEEDED:
                return run.failed(Cause.MOTION_FAILED, f"Dock: the base refused to drive: {result.message}")
        return run.failed(Cause.MOTION_FAILED, f"Dock: no contact with {dock} within {params.max_cycles} cycles")

    def _touched(self, base, dock: str, result, run: ActionRun, cycle: int) -> Outcome | None:
        touching = base.charging_contact()
        run.executed("dock_contact", result, contacts=list(result.contacts), cycles=cycle + 1)
        if touching == dock:
            return None
        return run.failed(Cause.BASE_BLOCKED, f"Dock: the base touched {', '.join(result.contacts)} but not the "
                                              f"charging contacts of {dock}",
                          tuple(c for c in result.contacts if st.movable(self.ctx, c)))

    def _look(self, sensor, marker: tuple, line: DockLine | None) -> DockLine | None:
        """Point the camera where the marker is believed to be and look; the dock line seen, or None."""
        marker_id, size, offset, _, dictionary = marker
        robot = self.ctx.robot
        if line is not None:
            robot.point_camera_at(line.marker_xyz)
        sighting = sensor.observe_marker(marker_id, size, dictionary)
        if sighting is None:
            return None
        world = robot.base_pose().compose(sighting.base_from_marker).matrix()
        normal = world[:2, 2]
        if not np.all(np.isfinite(world)) or np.linalg.norm(normal) < 0.5:
            return None  # a degenerate pose (the marker seen edge-on)
        normal = normal / np.linalg.norm(normal)
        right = np.array([-normal[1], normal[0]])  # the marker's right, seen from in front
        return DockLine(world[:2, 3] - right * offset, normal, world[:3, 3].copy())

    def _search_turn(self, base, dock: str, marker: tuple, searched: int) -> None:
        """Look where the map says the marker is: the camera there and the base turned towards it;
        after that, scan in steps of ``search_turn_rad``."""
        robot, params = self.ctx.robot, self.params
        prior = self._prior_marker(dock, marker)
        here = _xyyaw(robot.base_pose())
        if searched == 1 and prior is not None:
            robot.point_camera_at(prior)
            return
        bearing = math.atan2(prior[1] - here[1], prior[0] - here[0]) if prior is not None else here[2]
        turn = wrap_angle(bearing - here[2]) if searched == 2 else params.search_turn_rad
        turn = float(np.clip(turn, -2.5, 2.5))
        steps = max(1, int(math.ceil(abs(turn) / (params.turn_gain * params.control_period_s))))
        for _ in range(steps):
            base.drive_base((0.0, 0.0, turn / (steps * params.control_period_s)), duration_s=params.control_period_s)
        if prior is not None:
            robot.point_camera_at(prior)

    def _prior_marker(self, dock: str, marker: tuple) -> np.ndarray | None:
        """Where the marker should be from the dock's a-priori pose in the KB (the map)."""
        info = self.ctx.kb.kb.furniture_info(dock)
        pose, size = info.get("pose"), info.get("size")
        if pose is None or size is None:
            return None
        return pose.transform_point((float(size[0]) / 2, marker[2], marker[3]))


def _xyyaw(pose: Pose) -> np.ndarray:
    return np.array([pose.position[0], pose.position[1], pose.yaw])


def _near(here: np.ndarray, goal: np.ndarray, metres: float, radians: float) -> bool:
    return bool(np.linalg.norm(here[:2] - goal[:2]) < metres and abs(wrap_angle(goal[2] - here[2])) < radians)


def _command(here: np.ndarray, goal: np.ndarray, speed: float, params: DockParams) -> tuple[float, float, float]:
    """A proportional velocity towards ``goal`` in the base frame, at most ``speed``."""
    delta = goal[:2] - here[:2]
    c, s = math.cos(here[2]), math.sin(here[2])
    local = np.array([c * delta[0] + s * delta[1], -s * delta[0] + c * delta[1]]) * params.position_gain
    norm = float(np.linalg.norm(local))
    if norm > speed > 0:
        local *= speed / norm
    turn = params.turn_gain * wrap_angle(goal[2] - here[2])
    return float(local[0]), float(local[1]), float(turn)
