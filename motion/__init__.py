"""The Action Manager's motion planners: arm (OMPL joint space, certified edges, exact or sphere
collision model while planning), IK, and base (OMPL SE2).

Every OMPL query ends on a budget of validity checks (``max_checks``), not on seconds.

>>> from motion import planner_names
>>> "RRTConnect" in planner_names()
True
"""

from motion.arm.planner import CANDIDATE_PLANNERS, PLANNERS, ArmMotionPlanner, joint_limits, planner_names, seed_ompl
from motion.base import DEFAULT_BASE_MAX_CHECKS, BasePlanner, Footprint
from motion.budget import DEFAULT_MAX_CHECKS, DEFAULT_SAFETY_TIME_S, CheckBudget
from motion.certify import CertifiedEdge, CertifiedPath, certify_edge, certify_path, motion_bounds
from motion.collision import Clearance, CollisionChecker, HeldObject
from motion.arm.ik import InverseKinematics, IKReport, plan_to_pose
from motion.arm.planning import ArmPlanning, IKAnswer
from motion.params import MotionParams
from motion.results import MotionResult, MotionStatus
from motion.spheres.checker import SphereChecker

__all__ = [
    "ArmMotionPlanner", "ArmPlanning", "BasePlanner", "CANDIDATE_PLANNERS", "CertifiedEdge", "CertifiedPath",
    "CheckBudget", "Clearance", "CollisionChecker", "certify_edge", "certify_path", "motion_bounds",
    "DEFAULT_BASE_MAX_CHECKS", "DEFAULT_MAX_CHECKS", "DEFAULT_SAFETY_TIME_S", "Footprint", "HeldObject", "IKAnswer",
    "IKReport", "InverseKinematics", "MotionParams", "MotionResult", "MotionStatus", "PLANNERS", "joint_limits", "plan_to_pose",
    "planner_names", "seed_ompl", "SphereChecker",
]
