"""Joint-space arm motion planning with OMPL (the paper's AM, section III.B.5).

The planner is an OMPL geometric planner chosen by name through ``PLANNERS``
(``motion.registry``; re-exported here). The validity checker is a ``CollisionChecker``
(PyBullet), called from OMPL through a Python callable. OMPL's
discrete motion checks only propose a path: it is returned (SOLVED) only once every
straight edge between its vertices is certified (``motion.certify``).

A query stops on a budget of validity checks (``max_checks``, see ``motion.budget``),
never on seconds, so a seeded query returns the same path on a busy machine; the wall
clock (``safety_time_s``) is only a safety net. Every tunable's default is in
``motion.params.MotionParams``.
"""

from __future__ import annotations

import math
import time
from typing import Sequence

import numpy as np
import ompl.base as ob
import ompl.geometric as og

from core.errors import DomainError
from motion.arm.batch_motion import BATCH_PLANNERS, SphereMotionValidator
from motion.arm.simplify import set_planner_range, simplify_path
from motion.budget import CheckBudget, validated
from motion.certify import certify_edge, certify_path
from motion.collision import CollisionChecker
from motion.params import DEFAULT, FROM_PARAMS, MotionParams
from motion.registry import CANDIDATE_PLANNERS, PLANNERS, planner_names, seed_ompl
from motion.results import MotionResult, MotionStatus
from motion.spheres.bounds import sphere_bounds
from motion.spheres.checker import SphereChecker

__all__ = ["ArmMotionPlanner", "CANDIDATE_PLANNERS", "COLLISION_MODELS", "DEFAULT_COLLISION_MODEL", "PLANNERS",
           "interpolate", "joint_limits", "planner_names", "seed_ompl"]

#: Validity checking during planning: "spheres" (``SphereChecker``: the sphere model in
#: front of PyBullet, the same answers) or "exact" (PyBullet only). Certification is exact
#: either way. The default is "spheres": faster with the same answers
#: (benchmarks/collision_model.py measures both).
COLLISION_MODELS = ("spheres", "exact")
DEFAULT_COLLISION_MODEL = "spheres"


def _count(name: str, value) -> int:
    """``value`` as a whole number >= 1 (a count of passes or checks), else ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or int(value) != value or value < 1:
        raise ValueError(f"{name}: expected a whole number >= 1, got {value!r}")
    return int(value)


def _state_space(lower: np.ndarray, upper: np.ndarray) -> ob.RealVectorStateSpace:
    space = ob.RealVectorStateSpace(len(lower))
    bounds = ob.RealVectorBounds(len(lower))
    for i, (lo, hi) in enumerate(zip(lower, upper)):
        bounds.setLow(i, float(lo))
        bounds.setHigh(i, float(hi))
    space.setBounds(bounds)
    return space


def _to_state(space: ob.StateSpace, values: Sequence[float]):
    state = space.allocState()
    for i, v in enumerate(values):
        state[i] = float(v)
    return state


class ArmMotionPlanner:
    """Plans collision-free joint paths for the checker's joints.

    Parameters
    ----------
    checker: validity of configurations (robot, obstacles, held object).
    limits: (lower, upper) joint limits; default: read from the URDF through PyBullet.
    planner: an OMPL geometric planner name (``planner_names()``).
    max_checks: validity checks per query (start, goal, direct segment and planner; None:
        ``params.max_checks_per_query``, where it says how it was measured). When they are
        spent without an exact solution the status is BUDGET_EXHAUSTED. The simplification
        of a found path is bounded on its own (``simplify_checks``) and its checks are
        counted in ``validity_checks`` too.
    safety_time_s: wall-clock safety net per query (status TIMEOUT); far above normal use
        (None: ``params.safety_time_s_per_query``).
    simplify: shorten the path (``motion.arm.simplify.simplify_path``: shortcut passes
        until one gains under 1 %, at most ``simplify_passes`` passes (1: the single pass
        of before) and ``simplify_checks`` validity checks; deterministic under the seed;
        None: ``params.simplify_passes`` / ``params.simplify_max_checks``).
    range_fraction: the planner's range is this fraction of the start-goal distance
        (bounded, ``motion.arm.simplify.planner_range``); None: OMPL's default
        (a fifth of the space's extent); left out: ``params.range_fraction``.
    resolution: collision-checking step along motions, as a fraction of the space's
        extent (OMPL's ``setStateValidityCheckingResolution``).
    interpolation_step: the returned path has at most this joint-space distance (rad)
        between consecutive states.
    seed: seeds OMPL's RNG before each query so a run is reproduced from its seed.
    try_direct: first check the straight joint-space segment (OMPL's motion validator)
        and return it when free and certified; RRTConnect never tries it itself, and
        short motions such as pregrasp -> grasp are mostly straight.
    certify_margin_m: a path is SOLVED only when every straight edge between its vertices
        is certified (``motion.certify``: conservative advancement, no fixed
        resolution) to keep this clearance (metres) from the obstacles; 0.0 proves no
        penetration, a positive margin demands that clearance everywhere. A refused edge
        is replanned alone (``_repaired``: OMPL from its start to its end, 4x finer discrete
        checks); failing that the next path found is certified (after the first simplifying
        pass, as planned), and failing all the query goes back to OMPL (cleared, finer
        discrete checks), all within the budget.
    collision_model: the validity checks OMPL makes ("spheres": a ``SphereChecker`` in front
        of ``checker``, whole motions at once for ``BATCH_PLANNERS``; "exact": ``checker``
        alone); the answers are the same, certification always uses ``checker``.
    params: the motion tunables (``MotionParams``): the options left at None (or, for
        ``range_fraction``, left out) and the rest (repair rounds, certification, spheres).

    Raises
    ------
    BackendError: unknown planner name (the message lists the known ones).
    DomainError: an unknown ``collision_model``.
    ValueError: a budget that is not a whole number >= 1 or a safety net <= 0 s.
    """

    def __init__(
        self,
        checker: CollisionChecker,
        *,
        planner: str = "RRTConnect",
        max_checks: int | None = None,
        safety_time_s: float | None = None,
        simplify: bool = True,
        seed: int = 0,
        limits: tuple[Sequence[float], Sequence[float]] | None = None,
        resolution: float = 0.005,
        interpolation_step: float = 0.05,
        try_direct: bool = True,
        certify_margin_m: float = 0.0,
        collision_model: str = DEFAULT_COLLISION_MODEL,
        simplify_passes: int | None = None,
        simplify_checks: int | None = None,
        range_fraction: float | None = FROM_PARAMS,
        params: MotionParams = DEFAULT,
    ):
        self.params = params
        max_checks = params.max_checks_per_query if max_checks is None else max_checks
        safety_time_s = params.safety_time_s_per_query if safety_time_s is None else safety_time_s
        simplify_passes = params.simplify_passes if simplify_passes is None else simplify_passes
        simplify_checks = params.simplify_max_checks if simplify_checks is None else simplify_checks
        range_fraction = params.range_fraction if range_fraction is FROM_PARAMS else range_fraction
        if collision_model not in COLLISION_MODELS:
            raise DomainError(f"collision_model: expected one of {', '.join(COLLISION_MODELS)}, got {collision_model!r}")
        self.collision_model = collision_model
        if not certify_margin_m >= 0:
            raise ValueError(f"certify_margin_m: expected a distance >= 0, got {certify_margin_m!r}")
        self.certify_margin_m = float(certify_margin_m)
        self.try_direct = try_direct
        self.planner_class = PLANNERS.load(planner)
        self.planner_name = planner
        self.max_checks, self.safety_time_s = validated(max_checks, safety_time_s)
        self.checker = checker
        self.validity = checker  # what OMPL asks; ``plan`` sets it per query from ``collision_model``
        self.simplify = simplify
        self.simplify_passes, self.simplify_checks = (_count(name, value) for name, value in
                                                      (("simplify_passes", simplify_passes),
                                                       ("simplify_checks", simplify_checks)))
        if range_fraction is not None and not range_fraction > 0:
            raise ValueError(f"range_fraction: expected a fraction > 0 or None, got {range_fraction!r}")
        self.range_fraction = range_fraction
        self.seed = int(seed)
        self.resolution = float(resolution)
        self.interpolation_step = float(interpolation_step)
        self.lower, self.upper = self._limits(limits)

    def _limits(self, limits) -> tuple[np.ndarray, np.ndarray]:
        if limits is None:
            limits = joint_limits(self.checker.client, self.checker.body, self.checker.joints)
        lower, upper = (np.asarray(v, float) for v in limits)
        if lower.shape != (len(self.checker.joints),) or upper.shape != lower.shape or np.any(lower >= upper):
            raise ValueError(f"limits: expected lower < upper for {len(self.checker.joints)} joints, got {limits}")
        return lower, upper

    def _within_limits(self, q: np.ndarray) -> bool:
        return bool(np.all(q >= self.lower - 1e-9) and np.all(q <= self.upper + 1e-9))

    def plan(self, start_q: Sequence[float], goal_q: Sequence[float]) -> MotionResult:
        """A collision-free path from ``start_q`` to ``goal_q`` (robot state restored afterwards)."""
        start, goal = np.asarray(start_q, float), np.asarray(goal_q, float)
        n = len(self.checker.joints)
        if start.shape != (n,) or goal.shape != (n,):
            raise ValueError(f"plan: expected start and goal of {n} joint values, got {start.shape} and {goal.shape}")
        with self.checker.preserved_state():
            self.checker.refresh()
            self.validity = self._validity_checker()
            return self._plan(start, goal)

    def _validity_checker(self):
        """What OMPL's validity checks ask: the exact checker, or a sphere model in front of it
        (built once per checker, refreshed per query like the checker)."""
        if self.collision_model == "exact":
            return self.checker
        spheres = getattr(self.checker, "_sphere_model", None)
        if spheres is None:
            spheres = self.checker._sphere_model = SphereChecker(self.checker, params=self.params)
        else:
            spheres.refresh()
        return spheres

    def _bounds(self):
        """Certification's cheaper lower bounds: the sphere model's, when it is in use."""
        return sphere_bounds(self.validity) if isinstance(self.validity, SphereChecker) else None

    def _failure(self, status: MotionStatus, checks0: int, began: float, colliding=()) -> MotionResult:
        return MotionResult(
            status, planning_time_s=time.perf_counter() - began, validity_checks=self.checker.checks - checks0,
            colliding_at_goal=set(colliding), planner=self.planner_name,
        )

    def _plan(self, start: np.ndarray, goal: np.ndarray) -> MotionResult:
        began, checks0 = time.perf_counter(), self.checker.checks
        budget = CheckBudget(lambda: self.checker.checks, max_checks=self.max_checks, safety_time_s=self.safety_time_s)
        if not self._within_limits(start) or not self.validity.is_valid(start):  # the exact answer either way
            return self._failure(MotionStatus.START_IN_COLLISION, checks0, began)
        if not self._within_limits(goal):
            return self._failure(MotionStatus.GOAL_IN_COLLISION, checks0, began)
        colliding = self.validity.colliding_bodies(goal)
        if colliding:
            return self._failure(MotionStatus.GOAL_IN_COLLISION, checks0, began, colliding)
        seed_ompl(self.seed)  # before any OMPL object with an RNG (sampler, planner, simplifier) exists
        setup, space = self._setup(start, goal, budget)
        info = setup.getSpaceInformation()
        info.setup()
        if self.try_direct and info.checkMotion(_to_state(space, start), _to_state(space, goal)):
            edge = certify_edge(self.checker, start, goal, margin_m=self.certify_margin_m, max_checks=budget.left(),
                                bounds=self._bounds(), params=self.params)
            if edge.certified:  # e.g. pregrasp -> grasp
                return self._solved([start, goal], goal, checks0, began, edge.min_clearance_m)
        resolution = self.resolution
        while not budget.spent():
            status = setup.solve(budget.condition())
            if not setup.haveExactSolutionPath() or status.getStatus() != ob.PlannerStatus.EXACT_SOLUTION:
                break
            path = setup.getSolutionPath()
            raw = self._vertices(path, start, goal)
            vertices = self._simplified(info, path, start, goal, budget) + [raw] if self.simplify else [raw]
            for candidate in vertices:  # shortest first; the planner's own edges are shorter
                certificate = certify_path(self.checker, candidate, margin_m=self.certify_margin_m,
                                           max_checks=budget.left(), bounds=self._bounds(), params=self.params)
                if certificate.reason == "clearance":  # an edge grazes: replan that edge alone
                    candidate, certificate = self._repaired(candidate, certificate, budget, resolution / 4.0)
                if certificate.certified:
                    return self._solved(candidate, goal, checks0, began, certificate.min_clearance_m)
            # an edge grazed between the discrete checks: plan again (OMPL's RNG goes on from
            # its seed, so this stays reproducible) with discrete checks 4x finer
            resolution /= 4.0
            info.setStateValidityCheckingResolution(resolution)
            info.setup()
            setup.clear()
        return self._failure(budget.failure(), checks0, began)

    def _repaired(self, vertices, refused, budget: CheckBudget, resolution: float):
        """(vertices, certificate) with the refused edge replanned alone, or as given.

        An edge refused by certification grazes an obstacle between two discrete checks;
        planning the whole query again (4x finer) throws away the certified edges before it
        and the search that found them. Here OMPL plans only from the refused edge's start
        to its end, with checks ``resolution`` apart, and the certificate goes on from that
        edge (the edges before it are certified already); a replanned stretch refused again
        is replanned again, 4x finer, at most ``params.repair_rounds`` times. Measured: a front
        reach (ready -> coffee_can_1's pregrasp, tests/motion/test_paths.py, seed 3) whose
        three paths were all refused spent 6,539 checks without a path when planned again,
        1,858 with its path repaired."""
        path, k, clearances = list(vertices), refused.edge, [e.min_clearance_m for e in refused.edges[:refused.edge]]
        for _ in range(self.params.repair_rounds):
            detour = self._edge_path(path[k], path[k + 1], budget, resolution)
            self._repair_kept = None  # its setup, then its validator (a tuple drops its last item first)
            if detour is None:
                break
            path = path[:k] + detour + path[k + 2:]
            tail = certify_path(self.checker, path[k:], margin_m=self.certify_margin_m, max_checks=budget.left(),
                                bounds=self._bounds(), params=self.params)
            if tail.certified:
                tail.min_clearance_m = min([tail.min_clearance_m, *clearances])
                return path, tail
            if tail.reason != "clearance":
                break
            clearances += [e.min_clearance_m for e in tail.edges[:tail.edge]]
            k, resolution = k + tail.edge, resolution / 4.0
        return vertices, refused

    def _edge_path(self, a: np.ndarray, b: np.ndarray, budget: CheckBudget, resolution: float):
        """OMPL's vertices from ``a`` to ``b`` (discrete checks ``resolution`` apart), or None."""
        kept = getattr(self, "_motion_validator", None)  # alive with the main setup
        try:
            setup, _ = self._setup(a, b, budget)
            self._repair_kept = (getattr(self, "_motion_validator", None), setup)  # the setup dies first
            setup.getSpaceInformation().setStateValidityCheckingResolution(resolution)
            setup.getSpaceInformation().setup()
            status = setup.solve(budget.condition())
            if not setup.haveExactSolutionPath() or status.getStatus() != ob.PlannerStatus.EXACT_SOLUTION:
                return None
            return self._vertices(setup.getSolutionPath(), a, b)
        finally:
            self._motion_validator = kept

    def _simplified(self, info, path, start, goal, budget: CheckBudget) -> list[list[np.ndarray]]:
        """``path`` shortened to convergence, then as after the first pass when that differs
        (certified in that order: a refused edge of the short one need not lose the pass)."""
        first: list[list[np.ndarray]] = []
        with budget.separately(self.simplify_checks) as own:  # its own count of checks
            simplify_path(info, path, own, passes=self.simplify_passes, min_gain=self.params.simplify_min_gain_fraction,
                          on_pass=lambda k, p: first.append(self._vertices(p, start, goal)) if k == 1 else None)
        final = self._vertices(path, start, goal)
        if first and (len(first[0]) != len(final) or not np.array_equal(np.array(first[0]), np.array(final))):
            return [final, first[0]]
        return [final]

    def _solved(self, vertices, goal, checks0: int, began: float, min_clearance_m: float) -> MotionResult:
        return MotionResult(
            MotionStatus.SOLVED, path=interpolate(vertices, self.interpolation_step),
            planning_time_s=time.perf_counter() - began, validity_checks=self.checker.checks - checks0,
            planner=self.planner_name, goal=goal, certified=True, min_clearance_m=min_clearance_m,
        )

    def _setup(self, start: np.ndarray, goal: np.ndarray, budget: CheckBudget):
        space = _state_space(self.lower, self.upper)
        setup = og.SimpleSetup(space)
        checker, n = self.validity, len(start)
        # a check the budget refuses reports the state invalid without running it
        setup.setStateValidityChecker(lambda s: budget.check(lambda: checker.is_valid([s[i] for i in range(n)])))
        info = setup.getSpaceInformation()
        info.setStateValidityCheckingResolution(self.resolution)
        if isinstance(checker, SphereChecker) and self.planner_name in BATCH_PLANNERS:
            self._motion_validator = SphereMotionValidator(info, checker, budget, n)  # kept alive with the setup
            info.setMotionValidator(self._motion_validator)
        setup.setStartAndGoalStates(_to_state(space, start), _to_state(space, goal))
        objective = ob.PathLengthOptimizationObjective(info)
        objective.setCostThreshold(ob.Cost(math.inf))  # optimizing planners stop at the first solution
        setup.setOptimizationObjective(objective)
        planner = self.planner_class(info)
        set_planner_range(planner, info, float(np.linalg.norm(goal - start)), self.range_fraction, params=self.params)
        setup.setPlanner(planner)
        return setup, space

    @staticmethod
    def _vertices(path, start: np.ndarray, goal: np.ndarray) -> list[np.ndarray]:
        n = len(start)
        vertices = [np.array([s[i] for i in range(n)]) for s in path.getStates()]
        vertices[0], vertices[-1] = start.copy(), goal.copy()
        return vertices


def interpolate(vertices: Sequence[np.ndarray], step: float) -> list[np.ndarray]:
    """Straight segments between ``vertices`` cut so no two states are more than ``step`` apart."""
    states = [np.asarray(vertices[0], float)]
    for a, b in zip(vertices, vertices[1:]):
        a, b = np.asarray(a, float), np.asarray(b, float)
        pieces = max(1, int(math.ceil(np.linalg.norm(b - a) / step)))
        states.extend(a + (b - a) * (k / pieces) for k in range(1, pieces + 1))
    return states


def joint_limits(client: int, body: int, joints: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of ``joints`` from the URDF; continuous joints get [-pi, pi]."""
    import pybullet as p

    lower, upper = [], []
    for joint in joints:
        info = p.getJointInfo(body, joint, physicsClientId=client)
        lo, hi = info[8], info[9]
        if lo >= hi:  # continuous or unlimited joint
            lo, hi = -math.pi, math.pi
        lower.append(lo)
        upper.append(hi)
    return np.array(lower), np.array(upper)
