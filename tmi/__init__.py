"""Task-Motion Interface (paper III.B.4): symbolic actions -> goal poses -> motions -> outcomes.

>>> from tmi import yaw_schedule
>>> [round(y * 180 / 3.141592653589793) for y in yaw_schedule(0.0)][:5]
[0, 8, -8, 16, -16]
"""

from tmi.failures import (
    Diagnosis,
    TryRecord,
    classify_motion_failures,
    gripper_holds,
    release_ok,
    yaw_schedule,
)
from tmi.grasps import (
    Grasp,
    GraspSet,
    GripperModel,
    closing_width,
    grasp_pose,
    lift_pose,
    postgrasp_pose,
    pregrasp_pose,
    synthesize_grasps,
)
from tmi.interfaces import (
    ArmExecutor,
    BaseExecutor,
    CollisionCheck,
    Detection,
    MotionPlanning,
    Perception,
    PlanningScene,
    RobotBody,
)
from tmi.library import ActionLibrary, ActionSpec, StepSpec, load_library
from tmi.poses import BasePoseModel, Furniture, base_pose_for_point, base_pose_for_target, choose_slot, viewpoint

__all__ = [
    "ActionLibrary", "ActionSpec", "ArmExecutor", "BaseExecutor", "BasePoseModel", "CollisionCheck", "MotionPlanning", "Detection",
    "Diagnosis", "Furniture", "Grasp", "GraspSet", "GripperModel", "MAX_TRIES", "Perception", "PlanningScene",
    "RobotBody", "StepSpec", "TaskMotionExecutor", "TryRecord", "YAW_STEP_DEG", "base_pose_for_point",
    "base_pose_for_target", "choose_slot", "classify_motion_failures", "closing_width", "grasp_pose",
    "gripper_holds", "lift_pose", "load_library", "postgrasp_pose", "pregrasp_pose", "release_ok",
    "synthesize_grasps", "TmiParams", "viewpoint", "yaw_schedule",
]


def __getattr__(name):
    """``TaskMotionExecutor`` and ``TmiParams`` import OMPL (the motion budgets' defaults)
    and PyBullet: load them on first use only (and ``YAW_STEP_DEG``, ``MAX_TRIES``, which
    ``tmi.failures`` reads from ``TmiParams``)."""
    if name in ("YAW_STEP_DEG", "MAX_TRIES"):
        from tmi import failures

        return getattr(failures, name)
    if name == "TaskMotionExecutor":
        from tmi.executor import TaskMotionExecutor

        return TaskMotionExecutor
    if name == "TmiParams":
        from tmi.params import TmiParams

        return TmiParams
    raise AttributeError(f"module 'tmi' has no attribute {name!r}")
