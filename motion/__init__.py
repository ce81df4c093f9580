"""The motion planner: arm planning with OMPL in PyBullet, a sphere collision model, certification.

Entry points: ``ArmPlanning`` (``motion.arm.planning``: what the TMI calls; checkers, IK,
plans, straight hand lines), ``ArmMotionPlanner`` (``motion.arm.planner``: one OMPL
joint-space query), ``BasePlanner`` (``motion.base``: OMPL SE2 paths among furniture
footprints) and ``InverseKinematics`` (``motion.arm.ik``).

Subpackages: ``motion.arm`` (arm queries, IK, path shortening, batched motion checks) and
``motion.spheres`` (the compiled sphere model in front of PyBullet, and the lower bounds
certification steps on). Shared at the top: ``registry`` (``PLANNERS``, ``seed_ompl``),
``budget`` (``CheckBudget``), ``collision`` (``CollisionChecker``), ``certify``,
``kinematics``, ``results`` and ``params``.

An arm query flows query -> sampler (OMPL, seeded) -> checker (``SphereChecker``, PyBullet
where the spheres are not sure) -> certifier (``certify_path``: every straight edge
proven free) -> ``MotionResult``. Every OMPL query ends on a budget of validity checks
(``max_checks``), not on seconds. Every tunable is a field of ``MotionParams``
(``motion.params``). A new planner is added in ``motion.registry`` (see motion/README.md).

>>> from motion import planner_names
>>> "RRTConnect" in planner_names()
True
"""

from motion.arm.planner import ArmMotionPlanner, joint_limits
from motion.base import DEFAULT_BASE_MAX_CHECKS, BasePlanner, Footprint
from motion.budget import DEFAULT_MAX_CHECKS, DEFAULT_SAFETY_TIME_S, CheckBudget
from motion.certify import CertifiedEdge, CertifiedPath, certify_edge, certify_path, motion_bounds
from motion.collision import Clearance, CollisionChecker, HeldObject
from motion.arm.ik import InverseKinematics, IKReport, plan_to_pose
from motion.arm.planning import ArmPlanning, IKAnswer
from motion.params import MotionParams
from motion.registry import CANDIDATE_PLANNERS, PLANNERS, planner_names, seed_ompl
from motion.results import MotionResult, MotionStatus
from motion.spheres.checker import SphereChecker

__all__ = [
    "ArmMotionPlanner", "ArmPlanning", "BasePlanner", "CANDIDATE_PLANNERS", "CertifiedEdge", "CertifiedPath",
    "CheckBudget", "Clearance", "CollisionChecker", "certify_edge", "certify_path", "motion_bounds",
    "DEFAULT_BASE_MAX_CHECKS", "DEFAULT_MAX_CHECKS", "DEFAULT_SAFETY_TIME_S", "Footprint", "HeldObject", "IKAnswer",
    "IKReport", "InverseKinematics", "MotionParams", "MotionResult", "MotionStatus", "PLANNERS", "joint_limits",
    "plan_to_pose", "planner_names", "seed_ompl", "SphereChecker",
]
