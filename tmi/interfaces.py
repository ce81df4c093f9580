"""What the TMI needs from the robot, its sensors, the world and motion planning
(DESIGN.md: tmi never imports sim). None of these carries a simulator handle: bodies
are opaque keys that only the planning scene and the motion planning interpret, so a
real robot driver (and another planner) can stand in without touching ``tmi``.

``sim.Robot``, ``sim.Perception`` and ``sim.SimWorld`` satisfy the robot, perception,
executor and scene protocols structurally; ``motion.ArmPlanning`` provides
``MotionPlanning``.
"""

from __future__ import annotations

from typing import Any, ContextManager, Hashable, Iterable, Protocol, Sequence, runtime_checkable

from core.geometry import Pose

__all__ = [
    "RobotBody", "Detection", "Perception", "ArmExecutor", "BaseExecutor", "PlanningScene",
    "CollisionCheck", "IKVerdict", "MotionPlanning", "MarkerSensor", "DockingBase",
]


@runtime_checkable
class RobotBody(Protocol):
    """The robot as the TMI sees it: its state, its hand, its camera."""

    id: str
    hand_id: str
    ready_configuration: Sequence[float]
    max_opening: float
    radius: float
    mobile: bool  # False: a fixed base (FindObj looks from where it stands)

    def arm_configuration(self): ...

    def base_pose(self) -> Pose: ...

    def ee_pose(self) -> Pose: ...

    def gripper_opening(self) -> float: ...

    def point_camera_at(self, point) -> None: ...


class Detection(Protocol):
    """One perceived object: the bounding cuboid PCA fitted to its points."""

    id: str
    cls: str
    pose: Pose
    size: Sequence[float]
    visible_fraction: float
    confidence: float
    time: float


class Perception(Protocol):
    """Renders the robot's camera and returns the detected objects (paper's PR)."""

    def perceive(self, target_point=None, *, frames: int = 1, only=None) -> list[Any]: ...


class ExecutionReport(Protocol):
    """What an execution call returns: ``status`` is a ``core.status.ExecutionStatus``."""

    status: Any
    contacts: tuple[str, ...]
    duration_s: float
    message: str
    details: dict


class ArmExecutor(Protocol):
    """Runs arm and gripper motions on the robot with collision monitoring. ``phase``
    names the step or recovery motion (fault injection and logs key on it)."""

    def follow_arm_path(self, path, *, held=None, allowed_contacts=(), phase: str = "") -> ExecutionReport: ...

    def close_gripper(self) -> Any: ...

    def open_gripper(self) -> Any: ...

    def held_object(self) -> Any: ...

    def hand_contacts(self, name: str) -> Sequence[tuple]:
        """Where the robot touches ``name`` now: (part, unit normal from it toward the
        robot, normal force in newtons[, contact point on the robot, world frame]) per
        contact (a robot's tactile or force sensing; without the point, where the item
        sits in the hand is not corrected: ``tmi.actions.in_hand``)."""
        ...


class BaseExecutor(Protocol):
    """Runs base paths ((x, y, yaw) waypoints)."""

    def follow_base_path(self, path, *, allowed_contacts=(), phase: str = "") -> ExecutionReport: ...


class PlanningScene(Protocol):
    """The collision world's names: which KB individual an opaque body key is.

    The TMI takes goal poses only from the KB's beliefs; the geometry for collision
    checking is the motion planning's (on a real robot: the sensed occupancy), and the
    names map a colliding body back to the KB individual it is (for ``BLOCKED_BY``).
    """

    def name_of(self, body: Hashable) -> str | None: ...

    def body_of(self, individual: str) -> Hashable | None: ...


class CollisionCheck(Protocol):
    """A validity checker of arm configurations (counts its calls: the work budget)."""

    checks: int

    def is_valid(self, q) -> bool: ...

    def colliding_bodies(self, q) -> set: ...

    def link_boxes(self, q) -> list: ...

    def preserved_state(self) -> ContextManager: ...

    def refresh(self) -> None: ...


class IKVerdict(Protocol):
    """An IK answer: the solution, or how many solutions reached the pose but collided."""

    q: Any
    reachable: int


class MotionPlanning(Protocol):
    """IK, joint-space plans, straight hand lines and collision checks for one arm."""

    limits: tuple

    def checker(self, *, exclude: Iterable[str] = (), held=None, margin: float = 0.0,
                held_margin: float = 0.0) -> CollisionCheck: ...

    def held_checker(self, start_q, *, exclude: Iterable[str], held, margin: float) -> CollisionCheck: ...

    def held(self, item: str, world_from_ee: Pose, world_from_item: Pose, *, settle_m: float = 0.0) -> Any: ...

    def names(self, bodies: Iterable) -> tuple[str, ...]: ...

    def hit_names(self, bodies: Iterable) -> list[str]: ...

    def ik(self, pose: Pose, checker: CollisionCheck, *, seeds=None, seed: int = 0) -> IKVerdict: ...

    def movable_blockers(self, answer: IKVerdict, movable, ignore=()) -> tuple[str, ...]: ...

    def path_blockers(self, hits: Iterable, movable, ignore=(), *, every: bool = False) -> tuple[str, ...]: ...

    def line_hits(self, start_q, goal: Pose, checker: CollisionCheck, *, step: float = 0.01) -> list: ...

    def joint_line_hits(self, start_q, goal_q, checker: CollisionCheck, *, step_rad: float) -> list: ...

    def plan(self, start, goal, checker: CollisionCheck, *, max_checks: int, seed: int) -> Any: ...

    def cartesian(self, start_q, goal: Pose, checker: CollisionCheck, *, step: float = 0.01) -> Any: ...

    def shoulder(self): ...

    def reach_to(self, point) -> float: ...


# --- learned skills (seed 001; ``skills/`` provides a runner, ``knowplan`` wires it) ----------

class SkillResult(Protocol):
    """What a learned skill did: ``success`` (its check held, e.g. the container seen empty),
    ``phase`` (the step that decided it: ``grasp_and_lift``, ``shake``, ``verify_empty``),
    ``contents`` / ``contents_out`` (what the container held, what was seen out),
    ``moves``, ``sim_time_s``, a ``message``, and ``held``: whether the hand still holds the
    item (a skill that failed puts it back)."""

    success: bool
    phase: str
    contents: int
    contents_out: int
    moves: int
    sim_time_s: float
    message: str
    held: bool


@runtime_checkable
class SkillRunner(Protocol):
    """Runs a learned skill on the robot: ``skills()`` names the ones it has, ``run(skill,
    item, place, seed=)`` performs one on ``item`` standing on ``place``."""

    def skills(self) -> tuple[str, ...]: ...

    def run(self, skill: str, item: str, place: str, *, seed: int) -> SkillResult: ...


# --- battery and docking (seed 001; ``sim`` provides them, ``knowplan`` wires them) ----------

@runtime_checkable
class MarkerSensor(Protocol):
    """The camera as a fiducial sensor: renders an image, finds the ArUco marker in it and
    returns its pose from the corners and the intrinsics (``base_from_marker``: z out of the
    marker's face; ``pixels``: its side in the image), or None when it is not in view."""

    def observe_marker(self, marker_id: int, size_m: float, dictionary: str = "4x4_50") -> Any: ...


@runtime_checkable
class DockingBase(Protocol):
    """The base under velocity commands, its charging contacts and its battery (the Dock action).

    ``drive_base`` moves at (vx, vy, wz) in the base frame for ``duration_s`` and stops at the
    first contact (an ``ExecutionReport`` naming it); ``charging_contact`` is the contact switch
    (the dock whose contacts touch the robot's, or None); ``charge`` charges while they touch, up
    to ``until_fraction`` of the capacity or ``max_s`` seconds, and returns the level (Wh)."""

    def drive_base(self, velocity, *, duration_s: float) -> ExecutionReport: ...

    def charging_contact(self) -> str | None: ...

    def charge(self, *, until_fraction: float, max_s: float) -> float: ...

    def battery_level(self) -> float | None: ...
