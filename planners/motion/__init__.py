"""The Action Manager's motion planners: arm (OMPL joint space), IK, and base (OMPL SE2).

>>> from planners.motion import planner_names
>>> "RRTConnect" in planner_names()
True
"""

from planners.motion.arm import CANDIDATE_PLANNERS, PLANNERS, ArmMotionPlanner, joint_limits, planner_names, seed_ompl
from planners.motion.base import BasePlanner, Footprint
from planners.motion.collision import CollisionChecker, HeldObject
from planners.motion.ik import InverseKinematics, IKReport, plan_to_pose
from planners.motion.planning import ArmPlanning, IKAnswer
from planners.motion.results import MotionResult, MotionStatus

__all__ = [
    "ArmMotionPlanner", "ArmPlanning", "BasePlanner", "IKAnswer", "CANDIDATE_PLANNERS", "CollisionChecker", "Footprint", "HeldObject",
    "IKReport", "InverseKinematics", "MotionResult", "MotionStatus", "PLANNERS", "joint_limits", "plan_to_pose",
    "planner_names", "seed_ompl",
]
