"""Inverse kinematics for end-effector goal poses, within joint limits, from several seeds.

From each seed a damped-least-squares descent over the planned joints is tried first
(it stays near the seed); failing that, PyBullet's ``calculateInverseKinematics``
(null-space variant: joint limits, rest pose) gives a guess; it moves every movable joint of the body, so only
the planned joints are kept, and a damped-least-squares refinement over the planned
joints alone (PyBullet Jacobian) closes the remaining error. Every answer is verified
with forward kinematics against the tolerances and the limits: an unreachable pose
returns ``None``, never an exception, because "out of reach" is an ordinary outcome the
TMI turns into a MoveBase.

Of the valid solutions the one nearest a reference (the current or pregrasp
configuration) is returned: a far one (a wrist flip away) makes the joint-space motion
long and slow to plan. ``solve_approach`` picks a pregrasp from which the grasp is near,
since the pregrasp nearest the reference can sit on a joint limit with its grasp on
another branch.
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

import numpy as np
import pybullet as p

from core.geometry import Pose, rotation_from_quaternion
from motion.arm.ik_report import IKReport
from motion.arm.planner import ArmMotionPlanner
from motion.collision import CollisionChecker
from motion.params import DEFAULT, MotionParams
from motion.results import MotionResult, MotionStatus

#: the default of ``MotionParams.ik_near_rad``: a solution within this of the reference on
#: every joint is on its branch (rad); kept under the name other packages import
NEAR_RAD = DEFAULT.ik_near_rad


def _norm(v: np.ndarray) -> float:
    """``np.linalg.norm`` of a 1-D float vector, bit for bit (numpy computes sqrt(v.v) too),
    without its dispatch: IK calls it some 10^5 times an episode."""
    return math.sqrt(float(v.dot(v)))


def _rotation_error(target: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Axis-angle vector (world frame) rotating ``current`` onto ``target``."""
    r = target @ current.T
    cosine = (np.trace(r) - 1.0) / 2.0
    angle = np.arccos(-1.0 if cosine < -1.0 else 1.0 if cosine > 1.0 else cosine)  # np.clip's answer, cheaper
    if angle < 1e-9:
        return np.zeros(3)
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    norm = _norm(axis)
    if norm < 1e-9:  # angle near pi: take the axis from the symmetric part
        w, v = np.linalg.eigh((r + r.T) / 2.0)
        axis = v[:, np.argmax(w)]
        return axis * angle
    return axis / norm * angle



class InverseKinematics:
    """End-effector pose -> joint vector for ``joints`` of ``body``.

    Parameters
    ----------
    client, body, joints: the PyBullet body and the joints solved for (others stay put).
    ee_link: the link whose frame must reach the pose.
    limits: (lower, upper) of ``joints``.
    ready_q: a comfortable configuration used as a seed and as the null-space rest pose.
    checker: needed for ``collision_free=True`` (the planner's checker).
    params: the motion tunables (``MotionParams``) the ``solve`` options left at None come from.
    """

    def __init__(
        self,
        client: int,
        body: int,
        joints: Sequence[int],
        ee_link: int,
        limits: tuple[Sequence[float], Sequence[float]],
        *,
        ready_q: Sequence[float] | None = None,
        checker: CollisionChecker | None = None,
        max_iterations: int = 200,
        params: MotionParams = DEFAULT,
    ):
        self.params = params
        self.client, self.body, self.ee_link = int(client), int(body), int(ee_link)
        self.joints = [int(j) for j in joints]
        self.lower, self.upper = (np.asarray(v, float) for v in limits)
        self.ready_q = np.asarray(ready_q, float) if ready_q is not None else (self.lower + self.upper) / 2.0
        self.checker = checker
        self.max_iterations = max_iterations
        self.report = IKReport()
        self._movable = [
            j for j in range(p.getNumJoints(self.body, physicsClientId=self.client))
            if p.getJointInfo(self.body, j, physicsClientId=self.client)[2] != p.JOINT_FIXED
        ]
        missing = [j for j in self.joints if j not in self._movable]
        if missing:
            raise ValueError(f"InverseKinematics: joints {missing} of body {self.body} are fixed; expected movable joints")
        self._columns = [self._movable.index(j) for j in self.joints]

    # ----------------------------------------------------------------- kinematics
    def _set(self, q: np.ndarray) -> None:
        p.resetJointStatesMultiDof(self.body, self.joints, [[float(v)] for v in q], physicsClientId=self.client)

    def _all_positions(self) -> list[float]:
        return [s[0] for s in p.getJointStates(self.body, self._movable, physicsClientId=self.client)]

    def forward(self, q: Sequence[float]) -> Pose:
        """World pose of the end-effector link at ``q`` (sets the robot there)."""
        self._set(np.asarray(q, float))
        state = p.getLinkState(self.body, self.ee_link, computeForwardKinematics=True, physicsClientId=self.client)
        return Pose(tuple(state[4]), tuple(state[5]))

    def _target(self, target: Pose) -> tuple[np.ndarray, np.ndarray]:
        """(position, rotation matrix) of ``target``, kept for the target last asked: a
        refinement asks the same target at every step."""
        kept = getattr(self, "_kept_target", None)
        if kept is None or kept[0] is not target:
            kept = self._kept_target = (target, np.asarray(target.position), rotation_from_quaternion(target.orientation))
        return kept[1], kept[2]

    def _errors(self, q: np.ndarray, target: Pose) -> tuple[float, float, np.ndarray]:
        current = self.forward(q)
        position, rotation = self._target(target)
        dp = position - np.asarray(current.position)
        dr = _rotation_error(rotation, rotation_from_quaternion(current.orientation))
        return _norm(dp), _norm(dr), np.concatenate([dp, dr])

    def _jacobian(self) -> np.ndarray:
        positions = self._all_positions()
        zeros = [0.0] * len(positions)
        linear, angular = p.calculateJacobian(
            self.body, self.ee_link, [0.0, 0.0, 0.0], positions, zeros, zeros, physicsClientId=self.client
        )
        jac = np.array(linear + angular)  # the six rows as np.vstack gives them, without its dispatch
        offset = jac.shape[1] - len(self._movable)  # floating bases add 6 leading columns
        return jac[:, [offset + c for c in self._columns]]

    def _bullet_guess(self, seed: np.ndarray, target: Pose) -> np.ndarray:
        """PyBullet's null-space IK from ``seed``, keeping only the planned joints."""
        self._set(seed)
        current = np.asarray(self._all_positions())
        lower, upper = current - 1e-4, current + 1e-4  # non-planned joints pinned
        lower[self._columns], upper[self._columns] = self.lower, self.upper
        rest = current.copy()
        rest[self._columns] = self.ready_q
        damping = [10.0] * len(current)
        for c in self._columns:
            damping[c] = 0.05
        solution = p.calculateInverseKinematics(
            self.body, self.ee_link, target.position, target.orientation,
            lowerLimits=list(lower), upperLimits=list(upper), jointRanges=list(upper - lower + 1e-3),
            restPoses=list(rest), jointDamping=damping, maxNumIterations=100, residualThreshold=1e-5,
            physicsClientId=self.client,
        )
        return np.clip(np.asarray(solution)[self._columns], self.lower, self.upper)

    def _refine(self, q: np.ndarray, target: Pose, position_tolerance: float, orientation_tolerance: float) -> np.ndarray:
        """Damped least squares on the planned joints only, clamped to the limits."""
        damping = 0.05
        best_q, best = q, np.inf
        stalled = 0
        for _ in range(self.max_iterations):
            dpos, drot, error = self._errors(q, target)
            score = dpos / position_tolerance + drot / orientation_tolerance
            if score < best - 1e-3:
                best_q, best, stalled = q, score, 0
            else:
                stalled += 1
                if stalled > 15:  # stuck against a limit or in a singularity: give up on this seed
                    break
            if dpos < position_tolerance * 0.2 and drot < orientation_tolerance * 0.2:
                break
            jac = self._jacobian()
            step = jac.T @ np.linalg.solve(jac @ jac.T + damping**2 * np.eye(6), error)
            norm = _norm(step)
            if norm > 0.3:
                step *= 0.3 / norm
            q = np.minimum(np.maximum(q + step, self.lower), self.upper)  # np.clip's answer, cheaper
        return best_q

    def _from_seed(self, seed: np.ndarray, target: Pose, position_tolerance: float, orientation_tolerance: float):
        """Solutions from one seed: local DLS first (stays on the seed's branch: a pregrasp
        seed gives a grasp next to it), then PyBullet's null-space IK from the seed, refined."""
        seed = np.clip(seed, self.lower, self.upper)
        found = []
        for start in (lambda: seed, lambda: self._bullet_guess(seed, target)):
            q = self._refine(start(), target, position_tolerance, orientation_tolerance)
            dpos, drot, _ = self._errors(q, target)
            if dpos <= position_tolerance and drot <= orientation_tolerance:
                if all(np.linalg.norm(q - other) > 1e-3 for other in found):
                    found.append(q)
                    yield q

    # ----------------------------------------------------------------- public
    def seeds(self, rng: np.random.Generator, count: int) -> list[np.ndarray]:
        """Current configuration, the ready configuration, then ``count`` random ones."""
        current = np.asarray([s[0] for s in p.getJointStates(self.body, self.joints, physicsClientId=self.client)])
        random = [rng.uniform(self.lower, self.upper) for _ in range(count)]
        return [np.clip(current, self.lower, self.upper), self.ready_q.copy(), *random]

    def _current(self) -> np.ndarray:
        return np.asarray([s[0] for s in p.getJointStates(self.body, self.joints, physicsClientId=self.client)])

    def restart_seeds(self, reference: np.ndarray, count: int, radius: float) -> list[np.ndarray]:
        """``count`` seeds within ``radius`` rad of ``reference`` (every joint), drawn
        deterministically from the reference alone: the same query gives the same seeds."""
        rng = np.random.default_rng(0)
        return [np.clip(reference + rng.uniform(-radius, radius, reference.shape), self.lower, self.upper)
                for _ in range(count)]

    def solve(
        self,
        ee_pose: Pose,
        *,
        seeds: Iterable[Sequence[float]] | None = None,
        rng: np.random.Generator | None = None,
        random_seeds: int = 8,
        position_tolerance: float = 0.005,
        orientation_tolerance: float = 0.05,
        collision_free: bool = False,
        reference: Sequence[float] | None = None,
        near_rad: float | None = None,
        restarts: int | None = None,
        restart_rad: float | None = None,
        spare_seeds: int | None = None,
    ) -> np.ndarray | None:
        """A joint vector placing ``ee_link`` at ``ee_pose`` within tolerances and limits, or None.

        The answer is the valid solution nearest ``reference`` (default: the first seed,
        else the current configuration): the reference itself is tried first, then
        ``restarts`` seeds perturbed by up to ``restart_rad`` around it, then the other
        seeds. The first valid solution within ``near_rad`` of the reference on every
        joint ends the search (it is on the reference's branch: no wrist flip) and beats
        any farther one, however small its L2 distance; otherwise up to ``spare_seeds``
        more seeds are tried after the first valid solution and the valid solution with
        the smallest joint-space distance (L2, every joint counting alike) is returned. The work is bounded by the seeds: at most two refinements of
        ``max_iterations`` steps per seed, and a collision check only for a solution
        nearer than the best so far.

        With ``collision_free=True`` (needs ``checker``) solutions in collision are
        skipped; ``self.report.colliding_bodies`` then says what every reachable solution
        hit, which is how a blocked grasp is told apart from an unreachable one.
        The robot's joint state is restored on return. ``near_rad``, ``restarts``,
        ``restart_rad`` and ``spare_seeds`` left at None are ``params.ik_*``.
        """
        params = self.params
        near_rad = params.ik_near_rad if near_rad is None else near_rad
        restarts = params.ik_restarts if restarts is None else restarts
        restart_rad = params.ik_restart_rad if restart_rad is None else restart_rad
        spare_seeds = params.ik_spare_seeds if spare_seeds is None else spare_seeds
        if collision_free and self.checker is None:
            raise ValueError("solve(collision_free=True): expected the InverseKinematics to be given a checker")
        rng = rng if rng is not None else np.random.default_rng(0)
        candidates = [np.asarray(s, float) for s in seeds] if seeds is not None else self.seeds(rng, random_seeds)
        self.report = IKReport()
        saved = self._current()
        if reference is None:
            reference = candidates[0] if candidates else saved
        reference = np.clip(np.asarray(reference, float), self.lower, self.upper)
        ordered = [reference, *self.restart_seeds(reference, restarts, restart_rad)]
        ordered += [s for s in candidates if np.max(np.abs(np.clip(s, self.lower, self.upper) - reference)) > 1e-9]
        best, best_key, found_at = None, (True, np.inf), None
        try:
            for k, seed in enumerate(ordered):
                if found_at is not None and k > found_at + spare_seeds:
                    break
                for q in self._from_seed(seed, ee_pose, position_tolerance, orientation_tolerance):
                    if np.any(q < self.lower) or np.any(q > self.upper):
                        continue
                    self.report.reachable += 1
                    near = bool(np.max(np.abs(q - reference)) <= near_rad)
                    key = (not near, float(np.linalg.norm(q - reference)))  # a near one beats any far one
                    if key >= best_key:  # no better than a valid one: no need to check it
                        continue
                    if collision_free and (hits := self.checker.colliding_bodies(q)):
                        if self._note_collision(q, hits, ee_pose, position_tolerance, orientation_tolerance):
                            return best  # the hand itself is blocked: every solution would be
                        continue
                    best, best_key = q, key
                    found_at = k if found_at is None else found_at
                    if near:
                        return best
            return best
        finally:
            self._set(saved)
            if self.checker is not None and self.checker.held is not None:
                self.checker.set_configuration(saved)

    def _note_collision(self, q: np.ndarray, hits: set[int], ee_pose: Pose, position_tolerance: float,
                        orientation_tolerance: float) -> bool:
        """Record a reachable solution in collision in ``self.report``; whether its hand is blocked."""
        self.report.colliding_bodies |= hits
        self.report.solution_hits.append(frozenset(hits))
        self.report.solution_qs.append(np.array(q, float))
        self.report.hand_blocked = self._hand_blocked(q, ee_pose, hits, position_tolerance, orientation_tolerance)
        return self.report.hand_blocked

    def _hand_blocked(self, q: np.ndarray, ee_pose: Pose, hits: set[int], position_tolerance: float,
                      orientation_tolerance: float) -> bool:
        """The hand at ``q`` meets a fixed obstacle of ``hits`` deeper than another solution's
        hand can lie from it (the pose's tolerances plus this one's error): every solution collides."""
        hand_hits = getattr(self.checker, "hand_hits", None)
        if hand_hits is None:
            return False
        dpos, drot, _ = self._errors(q, ee_pose)
        return bool(hand_hits(q, self.ee_link, position_slack=position_tolerance + dpos,
                              angle_slack=orientation_tolerance + drot) & hits)

    def solve_approach(
        self,
        first: Pose,
        second: Pose,
        *,
        seeds: Iterable[Sequence[float]] | None = None,
        rng: np.random.Generator | None = None,
        random_seeds: int = 8,
        second_checker: CollisionChecker | None = None,
        near_rad: float | None = None,
        collision_free: bool = True,
        restarts: int = 4,
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """(q_first, q_second) for a move ``first`` -> ``second`` (a pregrasp, then the
        grasp) that stays on one IK branch, or None.

        A pregrasp solution nearest the reference can sit against a joint limit, and the
        grasp a few centimetres further then lies on another branch (a wrist flip away).
        So ``first`` is solved from each seed in turn (the first ones: the current and
        ready configurations) and ``second`` with that solution as the reference; the
        first pair within ``near_rad`` (every joint) is returned, else the closest pair.
        ``second_checker`` (default: this solver's) judges ``second``, where the target
        may be touched. Work: per seed one solve of ``first`` from it alone, and one of
        ``second`` from its solution. ``self.report`` is the last solve's. ``near_rad``
        left at None is ``params.ik_near_rad``.
        """
        near_rad = self.params.ik_near_rad if near_rad is None else near_rad
        rng = rng if rng is not None else np.random.default_rng(0)
        candidates = [np.asarray(s, float) for s in seeds] if seeds is not None else self.seeds(rng, random_seeds)
        checker, best, best_gap, firsts = self.checker, None, np.inf, []
        try:
            for seed in candidates:
                self.checker = checker
                q1 = self.solve(first, seeds=[seed], restarts=0, collision_free=collision_free)
                if q1 is None and self.report.hand_blocked:
                    break  # the hand at ``first`` meets a fixed obstacle from every seed
                if q1 is None or any(np.max(np.abs(q1 - other)) <= 1e-3 for other in firsts):
                    continue
                firsts.append(q1)
                self.checker = second_checker if second_checker is not None else checker
                q2 = self.solve(second, seeds=[q1], collision_free=collision_free, near_rad=near_rad,
                                restarts=restarts)
                if q2 is None and self.report.hand_blocked:
                    break  # and at ``second``, whatever the pregrasp
                if q2 is None:
                    continue
                gap = float(np.max(np.abs(q2 - q1)))
                if gap < best_gap:
                    best, best_gap = (q1, q2), gap
                if gap <= near_rad:
                    break
        finally:
            self.checker = checker
        return best


def plan_to_pose(
    planner: ArmMotionPlanner,
    ik: InverseKinematics,
    start_q: Sequence[float],
    ee_pose: Pose,
    *,
    rng: np.random.Generator | None = None,
) -> MotionResult:
    """Plan from ``start_q`` to some collision-free IK solution of ``ee_pose``.

    NO_IK when the pose is out of reach; GOAL_IN_COLLISION (with the bodies) when every
    reachable solution collides.
    """
    rng = rng if rng is not None else np.random.default_rng(planner.seed)
    start = np.asarray(start_q, float)
    if ik.checker is None:
        ik.checker = planner.checker
    with planner.checker.preserved_state():
        planner.checker.refresh()
        goal = ik.solve(ee_pose, seeds=[start, ik.ready_q, *ik.seeds(rng, 8)[2:]], collision_free=True)
    if goal is None:
        if ik.report.reachable:
            return MotionResult(
                MotionStatus.GOAL_IN_COLLISION, colliding_at_goal=set(ik.report.colliding_bodies), planner=planner.planner_name
            )
        return MotionResult(MotionStatus.NO_IK, planner=planner.planner_name)
    return planner.plan(start, goal)
