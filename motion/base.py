"""Base motion: SE2 planning around furniture footprints (global mode) and a straight approach (local mode).

The paper navigates globally with a map and A*, then switches to a local mode for the
last centimetres because localisation is not precise enough to get close. Here the
global mode is OMPL in SE2 against the footprints inflated by the robot's radius (the
robot is a disc for the global mode), and the local mode is a straight line.

A global query stops on a budget of validity checks (``max_checks``), as the arm's does;
the wall clock (``safety_time_s``) is only a safety net.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import ompl.base as ob
import ompl.geometric as og

from core.geometry import wrap_angle
from motion.budget import CheckBudget, validated
from motion.params import DEFAULT, MotionParams
from motion.registry import PLANNERS, seed_ompl
from motion.results import MotionResult, MotionStatus


@dataclass(frozen=True)
class Footprint:
    """An oriented rectangle on the floor: centre, yaw, depth (local x), width (local y)."""

    x: float
    y: float
    yaw: float
    depth: float
    width: float
    body: int | None = None  # the id reported in colliding_at_goal

    def distance(self, x: float, y: float) -> float:
        """Distance from the point to the rectangle (0 inside)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = x - self.x, y - self.y
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        ox, oy = max(abs(lx) - self.depth / 2.0, 0.0), max(abs(ly) - self.width / 2.0, 0.0)
        return math.hypot(ox, oy)


#: the default of ``MotionParams.base_max_checks_per_query`` (how it was measured is said
#: there), kept under the name other packages import
DEFAULT_BASE_MAX_CHECKS = DEFAULT.base_max_checks_per_query


class BasePlanner:
    """Plans (x, y, yaw) paths for a disc robot of ``robot_radius`` among footprints.

    Parameters
    ----------
    footprints: the furniture, as ``Footprint`` or its constructor arguments.
    robot_radius: metres kept between the base centre and every footprint (global mode).
    bounds: (xmin, xmax, ymin, ymax) of the floor.
    max_checks: validity checks per global query; spent without an exact solution, the
        status is BUDGET_EXHAUSTED (None: ``params.base_max_checks_per_query``).
    simplify_checks: validity checks the simplification of a found path may spend
        (None: ``params.base_simplify_max_checks``).
    safety_time_s: wall-clock safety net per query (status TIMEOUT); far above normal use
        (None: ``params.safety_time_s_per_query``).
    seed: seeds OMPL's RNG before each query.
    params: the motion tunables (``MotionParams``) the options left at None come from.
    """

    def __init__(
        self,
        footprints: Sequence[Footprint | tuple],
        robot_radius: float,
        bounds: tuple[float, float, float, float],
        *,
        max_checks: int | None = None,
        simplify_checks: int | None = None,
        safety_time_s: float | None = None,
        seed: int = 0,
        planner: str = "RRTConnect",
        interpolation_step: float = 0.05,
        params: MotionParams = DEFAULT,
    ):
        self.footprints = [f if isinstance(f, Footprint) else Footprint(*f) for f in footprints]
        if robot_radius < 0:
            raise ValueError(f"robot_radius: expected >= 0 metres, got {robot_radius}")
        xmin, xmax, ymin, ymax = bounds
        if not (xmin < xmax and ymin < ymax):
            raise ValueError(f"bounds: expected (xmin < xmax, ymin < ymax), got {bounds}")
        self.robot_radius = float(robot_radius)
        self.bounds = tuple(float(b) for b in bounds)
        max_checks = params.base_max_checks_per_query if max_checks is None else max_checks
        simplify_checks = params.base_simplify_max_checks if simplify_checks is None else simplify_checks
        safety_time_s = params.safety_time_s_per_query if safety_time_s is None else safety_time_s
        self.max_checks, self.safety_time_s = validated(max_checks, safety_time_s)
        self.simplify_checks, _ = validated(simplify_checks, safety_time_s)
        self.seed = int(seed)
        self.planner_name = planner
        self.planner_class = PLANNERS.load(planner)
        self.interpolation_step = float(interpolation_step)
        self.checks = 0

    def colliding(self, x: float, y: float, radius: float | None = None) -> set[int | None]:
        """Footprints (their ``body``, or index when None) the disc at (x, y) overlaps."""
        radius = self.robot_radius if radius is None else radius
        return {f.body if f.body is not None else i for i, f in enumerate(self.footprints) if f.distance(x, y) < max(radius, 1e-9)}

    def is_valid(self, x: float, y: float, radius: float | None = None) -> bool:
        self.checks += 1
        xmin, xmax, ymin, ymax = self.bounds
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            return False
        radius = self.robot_radius if radius is None else radius
        return all(f.distance(x, y) >= max(radius, 1e-9) for f in self.footprints)

    def plan(self, start: Sequence[float], goal: Sequence[float]) -> MotionResult:
        """Global mode: a collision-free (x, y, yaw) path from ``start`` to ``goal``."""
        began, checks0 = time.perf_counter(), self.checks
        start, goal = np.asarray(start, float), np.asarray(goal, float)

        def fail(status, colliding=()):
            return MotionResult(status, planning_time_s=time.perf_counter() - began, validity_checks=self.checks - checks0,
                                colliding_at_goal=set(colliding), planner=self.planner_name)

        if not self.is_valid(start[0], start[1]):
            return fail(MotionStatus.START_IN_COLLISION)
        if not self.is_valid(goal[0], goal[1]):
            return fail(MotionStatus.GOAL_IN_COLLISION, self.colliding(goal[0], goal[1]))
        budget = CheckBudget(lambda: self.checks, max_checks=self.max_checks, safety_time_s=self.safety_time_s)
        seed_ompl(self.seed)  # before any OMPL object with an RNG exists
        space = ob.SE2StateSpace()
        bounds = ob.RealVectorBounds(2)
        xmin, xmax, ymin, ymax = self.bounds
        bounds.setLow(0, xmin), bounds.setHigh(0, xmax), bounds.setLow(1, ymin), bounds.setHigh(1, ymax)
        space.setBounds(bounds)
        setup = og.SimpleSetup(space)
        # a check the budget refuses reports the state invalid without running it
        setup.setStateValidityChecker(lambda s: budget.check(lambda: self.is_valid(s.getX(), s.getY())))
        info = setup.getSpaceInformation()
        info.setStateValidityCheckingResolution(0.002)
        setup.setStartAndGoalStates(self._state(space, start), self._state(space, goal))
        setup.setPlanner(self.planner_class(info))
        if budget.spent():  # on the start and goal checks already
            return fail(budget.failure())
        status = setup.solve(budget.condition())
        if not setup.haveExactSolutionPath() or status.getStatus() != ob.PlannerStatus.EXACT_SOLUTION:
            return fail(budget.failure())
        budget.active = False
        path = setup.getSolutionPath()
        self._simplify(info, path)
        count = max(2, int(math.ceil(path.length() / self.interpolation_step)) + 1)
        path.interpolate(count)
        states = [np.array([s.getX(), s.getY(), s.getYaw()]) for s in path.getStates()]
        states[0], states[-1] = start.copy(), goal.copy()
        return MotionResult(MotionStatus.SOLVED, path=states, planning_time_s=time.perf_counter() - began,
                            validity_checks=self.checks - checks0, planner=self.planner_name, goal=goal)

    def _simplify(self, info, path) -> None:
        """OMPL's full simplification (shortcuts, B-spline smoothing, vertex reduction),
        stopped once ``simplify_checks`` checks are spent: deterministic (a count, not
        seconds) and bounded (OMPL tests the condition between its steps, each of which
        is bounded; checks are not refused here, so every step it keeps is verified)."""
        budget = CheckBudget(lambda: self.checks, max_checks=self.simplify_checks, safety_time_s=self.safety_time_s,
                             refuse=False)
        info.setStateValidityChecker(lambda s: budget.check(lambda: self.is_valid(s.getX(), s.getY())))
        og.PathSimplifier(info).simplify(path, budget.condition(), False)  # not atLeastOnce: the first round is unbounded

    @staticmethod
    def _state(space, pose: np.ndarray):
        state = space.allocState()
        state.setX(float(pose[0]))
        state.setY(float(pose[1]))
        state.setYaw(wrap_angle(float(pose[2])))  # SO2 bounds are [-pi, pi)
        return state

    def approach_path(
        self, from_pose: Sequence[float], to_pose: Sequence[float], step: float = 0.02, *, radius: float = 0.0
    ) -> MotionResult:
        """Local mode: a straight (x, y, yaw) line, checked against the bare footprints.

        ``radius`` is the clearance kept from the footprints (default 0: the base centre
        may come right up to the furniture, as the local mode is meant to).
        """
        began, checks0 = time.perf_counter(), self.checks
        a, b = np.asarray(from_pose, float), np.asarray(to_pose, float)
        count = max(2, int(math.ceil(np.hypot(*(b[:2] - a[:2])) / step)) + 1)
        dyaw = wrap_angle(b[2] - a[2])
        states = [np.array([*(a[:2] + t * (b[:2] - a[:2])), wrap_angle(a[2] + t * dyaw)]) for t in np.linspace(0.0, 1.0, count)]
        states[-1] = b.copy()
        result = MotionResult(MotionStatus.SOLVED, path=states, planner="straight-line", goal=b)
        for i, s in enumerate(states):
            if not self.is_valid(s[0], s[1], radius):
                status = (MotionStatus.START_IN_COLLISION if i == 0 else
                          MotionStatus.GOAL_IN_COLLISION if i == count - 1 else MotionStatus.PATH_IN_COLLISION)
                result = MotionResult(status, planner="straight-line", colliding_at_goal=self.colliding(s[0], s[1], radius))
                break
        result.planning_time_s = time.perf_counter() - began
        result.validity_checks = self.checks - checks0
        return result
