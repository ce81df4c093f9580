"""What the TMI needs from the robot, its sensors and the world (DESIGN.md: tmi never
imports sim). ``sim.Robot``, ``sim.Perception`` and ``sim.SimWorld`` satisfy these
protocols structurally; a real robot driver would implement the same few methods.
"""

from __future__ import annotations

from typing import Any, Iterable, Protocol, Sequence, runtime_checkable

from kb.geometry import Pose

__all__ = ["RobotBody", "Detection", "Perception", "ArmExecutor", "BaseExecutor", "PlanningScene"]


@runtime_checkable
class RobotBody(Protocol):
    """The robot's kinematic model in a PyBullet client (the motion planner's robot)."""

    client: int
    body: int
    arm_joints: Sequence[int]
    finger_joints: Sequence[int]
    base_joints: Sequence[int]
    ee_link: int
    ready_configuration: Sequence[float]
    max_opening: float
    radius: float
    id: str
    hand_id: str

    def arm_limits(self): ...

    def arm_configuration(self): ...

    def set_arm_configuration(self, q) -> None: ...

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

    def perceive(self, target_point=None) -> list[Any]: ...


class ArmExecutor(Protocol):
    """Runs arm and gripper motions on the robot with collision monitoring."""

    def follow_arm_path(self, path, **kwargs) -> Any: ...

    def close_gripper(self, *args, **kwargs) -> Any: ...

    def open_gripper(self, *args, **kwargs) -> Any: ...

    def held_object(self) -> Any: ...


class BaseExecutor(Protocol):
    """Runs base paths ((x, y, yaw) waypoints)."""

    def follow_base_path(self, path, **kwargs) -> Any: ...


class PlanningScene(Protocol):
    """The collision world the motion planner checks against, with names for its bodies.

    The TMI takes goal poses only from the KB's beliefs; the geometry for collision
    checking comes from here (on a real robot: the sensed occupancy), and the names map
    a colliding body back to the KB individual it is (for ``BLOCKED_BY``).
    """

    def obstacle_bodies(self, exclude: Iterable = ()) -> list[int]: ...

    def name_of(self, body: int) -> str | None: ...

    def body_of(self, individual: str) -> int | None: ...
