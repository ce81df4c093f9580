"""Arm motion queries for the TMI (``tmi.interfaces.MotionPlanning``): collision
checkers, IK, OMPL planning and straight hand lines over one robot in PyBullet.

It builds the checker for each kind of motion (free space, near the target, holding the
item) and maps colliding PyBullet bodies back to KB ids through the planning scene,
because the task planner reasons in KB names. Every query is bounded by work (validity
checks, IK iterations) and seeded by its caller, so a seeded run is reproducible.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Iterable

import numpy as np
import pybullet as p

from core.geometry import Pose
from motion.arm.planner import DEFAULT_COLLISION_MODEL, ArmMotionPlanner
from motion.arm.ik import InverseKinematics
from motion.arm.settle import settled_pose
from motion.certify import certify_edge
from motion.collision import CollisionChecker, HeldObject
from motion.params import DEFAULT, MotionParams
from motion.results import MotionResult, MotionStatus

__all__ = ["ArmPlanning", "IKAnswer"]

#: the default of ``MotionParams.path_margin_m`` (why it is 5 mm is said there), kept under
#: the name other packages import
PATH_MARGIN_M = DEFAULT.path_margin_m
#: the position tolerance of ``InverseKinematics.solve``'s default, which ``ik`` uses
IK_POSITION_TOLERANCE_M = 0.005

@dataclass
class IKAnswer:
    """An IK query's answer: the solution, or why there is none (unreachable / colliding)."""

    q: np.ndarray | None
    reachable: int = 0
    colliding: tuple[str, ...] = ()  # KB ids (or body names) hit by the reachable solutions
    colliding_bodies: frozenset[int] = frozenset()
    solution_hits: tuple[frozenset[int], ...] = ()  # per reachable solution: the bodies it hit
    solution_qs: tuple[np.ndarray, ...] = ()  # per reachable solution that collided: its joint vector
    beyond_reach: bool = False  # known unreachable from the arm's reach bound, no IK run (``ArmPlanning.reach_bound``)


class ArmPlanning:
    """IK and joint-space planning for ``robot`` (a ``sim.Robot``: PyBullet client, body,
    joints, links) among ``scene``'s bodies (``obstacle_bodies``/``name_of``/``body_of``).

    ``params`` (``MotionParams``) gives the tunables: the IK restarts and spare seeds of a
    goal query (``tmi_ik_*``), the planner range (``tmi_range_fraction``), the path margin
    (``path_margin_m`` when ``path_margin_m`` is None, ``margin_check_fraction``,
    ``min_path_margin_m``), and what the planners and certification read.
    """

    def __init__(self, robot, scene, *, planner: str = "RRTConnect", ik_random_seeds: int = 6,
                 certify_margin_m: float = 0.0, collision_model: str = DEFAULT_COLLISION_MODEL,
                 path_margin_m: float | None = None, params: MotionParams = DEFAULT):
        self.params = params
        path_margin_m = params.path_margin_m if path_margin_m is None else path_margin_m
        self.collision_model = collision_model  # validity checks while planning (certification is exact)
        self.certify_margin_m = float(certify_margin_m)  # clearance every returned edge is proven to keep
        if not path_margin_m >= 0:
            raise ValueError(f"path_margin_m: expected a distance >= 0, got {path_margin_m!r}")
        self.path_margin_m = float(path_margin_m)  # what ``plan``'s paths keep where their ends allow
        self.robot = robot
        self.scene = scene
        self.planner_name = planner
        self.ik_random_seeds = int(ik_random_seeds)
        self.limits = tuple(np.asarray(v, float) for v in robot.arm_limits())
        self.hand_link = int(getattr(robot, "hand_link", robot.ee_link))
        self._reach_bound: float | None = None

    # ------------------------------------------------------------ checkers
    def checker(self, *, exclude: Iterable[str] = (), held: HeldObject | None = None,
                margin: float = 0.0, held_margin: float = 0.0) -> CollisionChecker:
        """A checker against every scene body but the robot and the ``exclude``d KB ids."""
        exclude = [e for e in exclude if e]
        excluded_bodies = {self.scene.body_of(e) for e in exclude} - {None}
        obstacles = [b for b in self.scene.obstacle_bodies(exclude=tuple(exclude)) if b not in excluded_bodies]
        return CollisionChecker(self.robot.client, self.robot.body, self.robot.arm_joints, obstacles=obstacles,
                                held=held, margin=margin, held_margin=held_margin)

    def held_checker(self, start_q, *, exclude: Iterable[str], held: HeldObject, margin: float) -> CollisionChecker:
        """A checker that keeps ``margin`` around the carried object where it can: the
        object's pose in the hand is only believed (it may have slipped while grasping).
        The margin is the held object's only (the robot's base stands next to the floor
        and the furniture). Falls back to no margin when the start itself is that close."""
        exclude = list(exclude)
        checker = self.checker(exclude=exclude, held=held, held_margin=margin)
        with checker.preserved_state():
            checker.refresh()
            if checker.is_valid(start_q):
                return checker
        return self.checker(exclude=exclude, held=held)

    def held(self, item: str, world_from_ee: Pose, world_from_item: Pose, *,
             settle_m: float = 0.0) -> HeldObject | None:
        """The item attached to the hand as it will be once grasped at ``world_from_ee``;
        ``settle_m``: first moved out of fixed bodies it overlaps by at most that (``settle``)."""
        body = self.scene.body_of(item)
        if body is None:
            return None
        world_from_item = settled_pose(self.robot.client, body, world_from_item, self.scene.obstacle_bodies(),
                                       max_depth_m=settle_m)
        world_from_hand = self._hand_from_ee_at(world_from_ee)
        return HeldObject(body, self.hand_link, world_from_hand.inverse().compose(world_from_item))

    def _hand_from_ee_at(self, world_from_ee: Pose) -> Pose:
        """World pose of the hand link when the end-effector is at ``world_from_ee``."""
        if self.hand_link == self.robot.ee_link:
            return world_from_ee
        ee_from_hand = self.robot.link_pose(self.robot.ee_link).inverse().compose(self.robot.link_pose(self.hand_link))
        return world_from_ee.compose(ee_from_hand)

    def hit_names(self, bodies: Iterable[int]) -> list[str]:
        """KB ids of the bodies hit, sorted, and "self" when the robot hit itself."""
        bodies = set(bodies)
        return sorted(self.names(bodies)) + (["self"] if self.robot.body in bodies else [])

    def names(self, bodies: Iterable[int]) -> tuple[str, ...]:
        """KB ids of bodies (the robot itself is left out)."""
        names = []
        for body in bodies:
            if body == self.robot.body:
                continue
            name = self.scene.name_of(body)
            if name and name not in names:
                names.append(name)
        return tuple(names)

    # ------------------------------------------------------------ queries
    def _solver(self, checker: CollisionChecker) -> InverseKinematics:
        return InverseKinematics(
            self.robot.client, self.robot.body, self.robot.arm_joints, self.robot.ee_link, self.limits,
            ready_q=self.robot.ready_configuration, checker=checker, params=self.params,
        )

    def _ik_seeds(self, seeds: Iterable | None, seed: int) -> list[np.ndarray]:
        """``seeds``, then the ready and current configurations, then random ones from ``seed``."""
        rng = np.random.default_rng(seed)
        extra = [rng.uniform(*self.limits) for _ in range(self.ik_random_seeds)]
        candidates = [np.asarray(s, float) for s in (seeds or [])]
        candidates += [np.asarray(self.robot.ready_configuration, float), np.asarray(self.robot.arm_configuration())]
        return candidates + extra

    def ik(self, pose: Pose, checker: CollisionChecker, *, seeds: Iterable | None = None, seed: int = 0) -> IKAnswer:
        """A collision-free IK solution of ``pose``, or why there is none.

        The solution nearest the first of ``seeds`` (else the current configuration) is
        preferred (``InverseKinematics.solve``): it is tried first, then the ready and current configurations and random seeds drawn from
        ``seed`` (so the answer does not depend on the queries before it). A pose beyond the
        arm's reach bound (``reach_bound``) is answered at once, without IK (``beyond_reach``)."""
        if self.beyond_reach(pose):
            return IKAnswer(None, beyond_reach=True)
        solver = self._solver(checker)
        candidates = self._ik_seeds(seeds, seed)
        with checker.preserved_state():
            checker.refresh()
            reference = candidates[0] if seeds else np.asarray(self.robot.arm_configuration())
            q = solver.solve(pose, seeds=candidates, reference=reference, collision_free=True,
                             restarts=self.params.tmi_ik_restarts, spare_seeds=self.params.tmi_ik_spare_seeds)
        return self._answer(q, solver.report)

    def ik_approach(self, first: Pose, second: Pose, checker: CollisionChecker, second_checker: CollisionChecker,
                    *, seeds: Iterable | None = None, seed: int = 0) -> tuple[IKAnswer, IKAnswer]:
        """IK answers for a move ``first`` -> ``second`` (pregrasp, grasp) on one IK branch:
        a pregrasp from which the grasp is a short joint move, not a wrist flip away
        (``InverseKinematics.solve_approach``). Seeds as in ``ik``. When no pair exists,
        the answers say why (the pregrasp's, or the grasp's from the pregrasp)."""
        if self.beyond_reach(first) or self.beyond_reach(second):
            return self.ik(first, checker, seeds=seeds, seed=seed), IKAnswer(None, beyond_reach=self.beyond_reach(second))
        solver = self._solver(checker)
        candidates = self._ik_seeds(seeds, seed)
        with checker.preserved_state(), second_checker.preserved_state():
            checker.refresh()
            second_checker.refresh()
            pair = solver.solve_approach(first, second, seeds=candidates, second_checker=second_checker)
        if pair is not None:
            return IKAnswer(pair[0], 1), IKAnswer(pair[1], 1)
        first_answer = self.ik(first, checker, seeds=seeds, seed=seed)
        if first_answer.q is None:
            return first_answer, IKAnswer(None)
        return first_answer, self.ik(second, second_checker, seeds=[first_answer.q], seed=seed)

    def _answer(self, q, report) -> IKAnswer:
        bodies = frozenset(report.colliding_bodies)
        return IKAnswer(q, report.reachable, self.names(bodies), bodies, tuple(report.solution_hits),
                        solution_qs=tuple(report.solution_qs))

    def movable_blockers(self, answer: IKAnswer, movable, ignore=()) -> tuple[str, ...]:
        """KB ids hit by the IK solutions that collided with movable objects only (not the
        robot itself, not furniture): relocating those would free such a solution."""
        names: list[str] = []
        for hits in answer.solution_hits:
            if self.robot.body in hits:
                continue
            hit_names = [n for n in self.names(hits) if n not in ignore]
            if hit_names and all(movable(n) for n in hit_names):
                names += [n for n in hit_names if n not in names]
        return tuple(names)

    def path_blockers(self, hits: Iterable[Iterable[int]], movable, ignore=(), *, every: bool = False) -> tuple[str, ...]:
        """KB ids of the movable objects that states of a path collide with (``hits``: the
        bodies per state, from ``line_hits`` or ``joint_line_hits``).

        ``every`` False: only states that hit movable objects alone count (not the robot
        itself, furniture or an ``ignore``d id): a path the planner might have bent around
        them. ``every`` True: every movable object any state hits (the path is the one that
        would run, e.g. a straight hand line: whatever it passes through must be moved)."""
        names: list[str] = []
        for bodies in hits:
            found = [n for n in self.names(bodies) if n not in ignore]
            movables = [n for n in found if movable(n)]
            if not every and (self.robot.body in bodies or len(movables) < len(found)
                              or len(self.names(bodies)) > len(found)):
                continue
            names += [n for n in movables if n not in names]
        return tuple(names)

    def line_hits(self, start_q, goal: Pose, checker: CollisionChecker, *, step: float = 0.01) -> list[frozenset[int]]:
        """The bodies each waypoint of the straight hand line from ``start_q`` to ``goal``
        collides with (the arm, the hand and the held object; one validity check each).

        Unlike ``cartesian`` it does not stop at the first collision: what the whole line
        sweeps through is what stands in the approach's way, not only its first contact. A
        waypoint without an IK solution near the previous one is left out."""
        solver = self._solver(checker)
        q = np.asarray(start_q, float)
        hits: list[frozenset[int]] = []
        with checker.preserved_state():
            checker.refresh()
            a, b = np.asarray(solver.forward(q).position), np.asarray(goal.position)
            count = max(1, int(math.ceil(np.linalg.norm(b - a) / step)))
            for k in range(1, count + 1):
                waypoint = Pose(tuple(a + (b - a) * (k / count)), goal.orientation)
                nxt = solver.solve(waypoint, seeds=[q], position_tolerance=0.003, orientation_tolerance=0.03)
                if nxt is None or np.max(np.abs(nxt - q)) > 0.35:
                    continue
                q = nxt
                hits.append(frozenset(checker.colliding_bodies(q)))
        return hits

    def joint_line_hits(self, start_q, goal_q, checker: CollisionChecker, *, step_rad: float) -> list[frozenset[int]]:
        """The bodies each state of the straight joint-space line ``start_q`` -> ``goal_q``
        collides with, one state every ``step_rad`` of the largest joint motion (one validity
        check each): where a planner found no path, what stands between its ends."""
        start, goal = np.asarray(start_q, float), np.asarray(goal_q, float)
        count = max(1, int(math.ceil(float(np.max(np.abs(goal - start))) / step_rad)))
        with checker.preserved_state():
            checker.refresh()
            return [frozenset(checker.colliding_bodies(start + (goal - start) * (k / count)))
                    for k in range(1, count)]

    def plan(self, start, goal, checker: CollisionChecker, *, max_checks: int, seed: int,
             safety_time_s: float | None = None) -> MotionResult:
        """An OMPL path between two configurations within ``max_checks`` validity checks,
        seeded with ``seed`` (``safety_time_s``: the wall-clock safety net only; None:
        ``params.safety_time_s_per_query``).

        The path keeps ``path_margin_m`` from every obstacle, planned and certified with
        that margin, or the obstacle clearance of its start or goal when one is nearer (an
        open hand next to the item it just let go may leave it; ``_keeping_clearance``).
        Where no such path is found within ``margin_check_fraction * max_checks`` (a deep reach
        between two boards), the query is planned again without the margin, with its whole
        budget (the path it would have had without one; the checks of both count)."""
        safety_time_s = self.params.safety_time_s_per_query if safety_time_s is None else safety_time_s
        kept = self._keeping_clearance(checker, start, goal)
        if kept is checker:
            return self._plan_with(checker, start, goal, max_checks, seed, safety_time_s)
        first = self._plan_with(kept, start, goal, max(1, int(max_checks * self.params.margin_check_fraction)), seed, safety_time_s)
        if first.solved or first.status in (MotionStatus.START_IN_COLLISION, MotionStatus.GOAL_IN_COLLISION):
            return first
        result = self._plan_with(checker, start, goal, max_checks, seed, safety_time_s)
        result.validity_checks += first.validity_checks
        result.planning_time_s += first.planning_time_s
        return result

    def _plan_with(self, checker, start, goal, max_checks: int, seed: int, safety_time_s: float) -> MotionResult:
        planner = ArmMotionPlanner(checker, planner=self.planner_name, max_checks=max_checks, seed=seed,
                                   safety_time_s=safety_time_s, limits=self.limits,
                                   certify_margin_m=self.certify_margin_m, collision_model=self.collision_model,
                                   range_fraction=self.params.tmi_range_fraction, params=self.params)
        return planner.plan(start, goal)

    def _keeping_clearance(self, checker: CollisionChecker, start, goal) -> CollisionChecker:
        """``checker`` with the margin a free-space path keeps: ``path_margin_m``, relaxed to
        the obstacle clearance of ``start`` and ``goal`` (so neither becomes invalid), never
        below ``checker``'s own. The copy shares the check count and is kept on ``checker``
        for the next query with the same margin (its sphere model is built once)."""
        if self.path_margin_m <= checker.margin:
            return checker
        with checker.preserved_state():
            nearest = min(_obstacle_clearance(checker, q, self.path_margin_m) for q in (start, goal))
        eps_m = self.params.certify_eps_m
        margin = min(self.path_margin_m, nearest - 2 * eps_m)
        if margin < max(self.params.min_path_margin_m, checker.margin + eps_m):
            return checker
        margin = round(margin, 4) if margin < self.path_margin_m else self.path_margin_m
        copies = checker.__dict__.setdefault("_margin_copies", {})
        if margin not in copies:
            copy = CollisionChecker(checker.client, checker.body, checker.joints, obstacles=checker.obstacles,
                                    self_collision=bool(checker.self_pairs), held=checker.held,
                                    ignore_pairs=checker._ignored, margin=margin,
                                    held_margin=max(checker.held_margin, margin))
            copy.stats = checker.stats  # the caller counts the query's checks on its checker
            copies[margin] = copy
        return copies[margin]  # the planner refreshes its obstacle boxes per query

    def cartesian(self, start_q, goal: Pose, checker: CollisionChecker, *, step: float = 0.01) -> MotionResult:
        """A straight end-effector line from the pose at ``start_q`` to ``goal`` (orientation
        kept), by IK at every ``step`` metres seeded with the previous solution.

        This is the cautious approach into clutter of the paper's (C): a joint-space
        planner may sweep the fingers sideways through the target; a straight line does not.
        Fails with NO_IK when a waypoint is unreachable or the arm would jump (a wrist flip),
        with GOAL_IN_COLLISION / PATH_IN_COLLISION (and the bodies) when a waypoint collides,
        and with PATH_IN_COLLISION (and the nearest bodies) when the joint-space segment
        between two waypoints cannot be certified collision-free (``certify_edge``).
        """
        began, checks0 = time.perf_counter(), checker.checks
        solver = self._solver(checker)
        q = np.asarray(start_q, float)
        with checker.preserved_state():
            checker.refresh()
            start_pose = solver.forward(q)
            a, b = np.asarray(start_pose.position), np.asarray(goal.position)
            count = max(1, int(math.ceil(np.linalg.norm(b - a) / step)))
            path = [q.copy()]
            nearest = float("inf")

            def failure(status, bodies=()):
                return MotionResult(status, planning_time_s=time.perf_counter() - began,
                                    validity_checks=checker.checks - checks0, colliding_at_goal=set(bodies),
                                    planner="cartesian")

            for k in range(1, count + 1):
                waypoint = Pose(tuple(a + (b - a) * (k / count)), goal.orientation)
                nxt = solver.solve(waypoint, seeds=[q], position_tolerance=0.003, orientation_tolerance=0.03)
                if nxt is None or np.max(np.abs(nxt - q)) > 0.35:
                    return failure(MotionStatus.NO_IK)
                hits = checker.colliding_bodies(nxt)
                if hits:
                    return failure(MotionStatus.GOAL_IN_COLLISION if k == count else MotionStatus.PATH_IN_COLLISION, hits)
                edge = certify_edge(checker, q, nxt, margin_m=self.certify_margin_m, params=self.params)
                if not edge.certified:
                    return failure(MotionStatus.PATH_IN_COLLISION, edge.blocking)
                nearest = min(nearest, edge.min_clearance_m)
                q = nxt
                path.append(q.copy())
        return MotionResult(MotionStatus.SOLVED, path=path, planning_time_s=time.perf_counter() - began,
                            validity_checks=checker.checks - checks0, planner="cartesian", goal=q,
                            certified=True, min_clearance_m=nearest)

    def shoulder(self) -> np.ndarray:
        """World position of the arm's shoulder (joint 2): where reach is measured from."""
        return np.asarray(self.robot.link_pose(self.robot.arm_joints[1]).position)

    def reach_to(self, point) -> float:
        return float(np.linalg.norm(np.asarray(point, float) - self.shoulder()))

    def reach_bound(self) -> float:
        """An upper bound of the end-effector's distance from the shoulder over every arm
        configuration: the sum of the fixed distances between consecutive link frames on
        the chain from the shoulder's link to the end-effector (each pair is rigid in one
        link, so by the triangle inequality no configuration reaches farther). Computed
        once per robot: a goal beyond it is known unreachable without IK, which otherwise
        runs every seed to its iteration limit before it says so."""
        if self._reach_bound is None:
            client, body = self.robot.client, self.robot.body
            chain, link = [], self.robot.ee_link
            while link != self.robot.arm_joints[1]:
                if link == -1:  # the end-effector does not hang below the shoulder: no bound
                    self._reach_bound = math.inf
                    return self._reach_bound
                chain.append(link)
                link = p.getJointInfo(body, link, physicsClientId=client)[16]
            points = [self.shoulder()] + [np.asarray(p.getLinkState(body, k, computeForwardKinematics=True,
                                                                    physicsClientId=client)[4])
                                          for k in reversed(chain)]
            self._reach_bound = float(sum(np.linalg.norm(b - a) for a, b in zip(points, points[1:])))
        return self._reach_bound

    def beyond_reach(self, pose: Pose, tolerance_m: float = IK_POSITION_TOLERANCE_M) -> bool:
        """Whether ``pose`` lies farther from the shoulder than any configuration reaches
        (``reach_bound``, plus the IK's position tolerance)."""
        return self.reach_to(pose.position) > self.reach_bound() + tolerance_m


def _obstacle_clearance(checker: CollisionChecker, q, cap: float) -> float:
    """The smallest distance at ``q`` between the robot (or the held object) and an obstacle,
    capped at ``cap`` (self pairs do not count: no margin applies to them); one check."""
    report = checker.clearance(q, cap)
    distances = [d for d, _ in report.links.values()] + ([report.held[0]] if report.held is not None else [])
    return min([cap, *distances])
