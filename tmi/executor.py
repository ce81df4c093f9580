"""The Task-Motion Interface executor: one symbolic action in, an ``Outcome`` out.

``TaskMotionExecutor.execute(action)`` follows the paper's Figure 8:
(A) the action library splits the action into steps; (B) goal poses come from the KB's
beliefs (item poses, furniture, empty slots) and grasp synthesis; (C) pregrasp/postgrasp
poses put the long motion in free space; (D) when planning fails the approach yaw is
varied (0, +-8, ..., +-40 degrees) within a time limit, and a failure is explained as a
``Cause`` the task planner acts on. Execution results (gripper joint values, perception)
are checked and written back into the KB.

Poses of items are read from the KB only; the simulator provides the robot's body, its
sensors and the collision geometry (``PlanningScene``), never a target's pose.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any, Callable

import numpy as np

from kb.geometry import Pose
from planners.actions import Action, Cause, Outcome
from planners.motion import BasePlanner, Footprint, MotionStatus

from tmi import failures as fl
from tmi import grasps as gr
from tmi import poses as ps
from tmi.arm import PANDA_REACH, ArmPlanning
from tmi.library import ActionLibrary, ActionSpec, load_library

__all__ = ["TaskMotionExecutor", "HeldState"]

_WORLD_Z = np.array([0.0, 0.0, 1.0])


@dataclass
class HeldState:
    """What the hand holds, as the TMI believes it: item, its pose in the hand, its size."""

    item: str
    ee_from_item: Pose
    size: tuple[float, float, float]
    shape: str = "box"
    picked_at: Pose | None = None  # the item's (upright) pose when it was grasped


@dataclass
class _Try:
    """One yaw try of a pick or release: its goal poses, the motions planned, the verdict."""

    yaw: float
    goals: dict[str, Any] = field(default_factory=dict)
    plans: dict[str, Any] = field(default_factory=dict)
    record: fl.TryRecord | None = None


class _Run:
    """Book-keeping of one action: motions, tries and seconds per phase."""

    def __init__(self, action: Action, deadline: fl.Deadline):
        self.action = action
        self.deadline = deadline
        self.motions: list[dict[str, Any]] = []
        self.tries = 0
        self.timings = {"tmi": 0.0, "motion": 0.0, "execution": 0.0, "perception": 0.0}
        self.started = time.perf_counter()

    def add(self, phase: str, seconds: float) -> None:
        self.timings[phase] = self.timings.get(phase, 0.0) + seconds

    def motion(self, kind: str, result, **extra) -> None:
        status = result.status.name if hasattr(result, "status") else str(result)
        self.motions.append(
            {
                "kind": kind,
                "status": status,
                "time_s": float(getattr(result, "planning_time_s", 0.0)),
                "checks": int(getattr(result, "validity_checks", 0)),
                "planner": getattr(result, "planner", ""),
                **extra,
            }
        )

    def details(self) -> dict[str, Any]:
        total = time.perf_counter() - self.started
        accounted = sum(v for k, v in self.timings.items() if k != "tmi")
        self.timings["tmi"] = max(0.0, total - accounted)
        return {"motions": self.motions, "tries": self.tries, "timings": dict(self.timings)}

    def ok(self, message: str = "") -> Outcome:
        return Outcome.ok(self.action, message=message, **self.details())

    def failed(self, cause: Cause, message: str, objects=()) -> Outcome:
        return Outcome.failed(self.action, cause, message, objects=tuple(objects), **self.details())


class TaskMotionExecutor:
    """Executes ``MoveBase``, ``FindObj``, ``PickObject``, ``ReleaseObject`` (and
    ``ReleaseAside``) on a robot, planning with OMPL and reasoning with the KB.

    Parameters
    ----------
    kb: the knowledge base (beliefs are read from it and observations written to it).
    robot: the robot body (``tmi.interfaces.RobotBody``; ``sim.Robot`` fits).
    perception: ``perceive(target_point) -> detections`` (``sim.Perception`` fits).
    arm_executor: runs arm paths and the gripper, says what is held; also the planning
        scene (``obstacle_bodies``/``name_of``/``body_of``) and base executor unless
        ``scene`` / ``base_executor`` are given (``sim.SimWorld`` is all three).
    motion_planner: OMPL planner name; ``planning_time_limit`` per query (paper: 0.5 s).
    time_limit_per_action: the budget of the yaw-variation loop and the whole action.
    clock: the time stamped on KB events (default: ``time.time``; pass the simulator's
        clock so KB events and detections share one time line).
    shape_of: item id -> ``"box"`` or ``"cylinder"`` (the a-priori shape; the KB does not
        keep shapes yet). Default: ``kb.shape_of`` when the KB has it, else ``"box"``.
    """

    def __init__(
        self,
        kb,
        robot,
        perception,
        arm_executor,
        *,
        base_executor=None,
        scene=None,
        motion_planner: str = "RRTConnect",
        planning_time_limit: float = 0.5,
        time_limit_per_action: float = 30.0,
        seed: int = 0,
        library: ActionLibrary | None = None,
        gripper: gr.GripperModel | None = None,
        base_model: ps.BasePoseModel | None = None,
        max_tries: int = fl.MAX_TRIES,
        find_viewpoints: int = 3,
        clock: Callable[[], float] | None = None,
        shape_of: Callable[[str], str] | None = None,
    ):
        self.kb = kb
        self.robot = robot
        self.perception = perception
        self.arm_executor = arm_executor
        self.base_executor = base_executor or arm_executor
        self.scene = scene or arm_executor
        self.library = library or load_library()
        self.gripper = gripper or gr.GripperModel(max_opening=float(getattr(robot, "max_opening", 0.08)))
        self.base_model = base_model or ps.BasePoseModel(
            arm_offset=_arm_offset(robot), robot_radius=float(getattr(robot, "radius", 0.3))
        )
        self.time_limit = float(time_limit_per_action)
        self.max_tries = int(max_tries)
        self.find_viewpoints = int(find_viewpoints)
        self.clock = clock or time.time
        self.shape_lookup = shape_of
        self.seed = int(seed)
        self.arm = ArmPlanning(robot, self.scene, planner=motion_planner, time_limit=planning_time_limit, seed=seed)
        self.max_reach = float(getattr(robot, "max_reach", PANDA_REACH))
        self.held: HeldState | None = None
        self.release_drop = 0.01  # the item is let go this far above its surface
        self.release_above = 0.05  # the prerelease pose is this far above the release pose
        self.held_margin = 0.02  # clearance around a carried object in free-space motions
        self.look_frames = 3  # camera frames fused per look
        self.grasp_look_frames = 8  # frames fused by the close look right before a grasp
        self._look_attempts: dict[tuple[str, str], int] = {}
        self._pick_failures: dict[str, int] = {}  # failed picks per item (shift the base)
        self._ik_failures: dict[tuple, fl.TryRecord] = {}  # IK verdicts that need no second query
        self._handlers = {
            "MoveBase": self._move_base,
            "FindObj": self._find_obj,
            "PickObject": self._pick,
            "ReleaseObject": self._release,
            "ReleaseAside": self._release,
        }

    # ================================================================= front door
    def execute(self, action: Action) -> Outcome:
        """Run one symbolic action; every outcome carries motions, tries, timings, cause."""
        spec = self.library[action.name]
        if action.name not in self._handlers:
            raise KeyError(f"{action.name}: in the library but no TMI handler; known: {', '.join(self._handlers)}")
        args = spec.bind(action.args)
        run = _Run(action, fl.Deadline(self.time_limit))
        return self._handlers[action.name](spec, args, run)

    # ================================================================= MoveBase
    def _move_base(self, spec: ActionSpec, args: dict, run: _Run) -> Outcome:
        target = args["to"]
        began = time.perf_counter()
        goal = self._base_goal(target)
        if goal is None:
            return run.failed(Cause.BASE_BLOCKED, f"MoveBase: no base pose known for target {target!r}")
        run.add("tmi", 0.0)
        for step in spec.steps:
            if step.primitive == "base_plan":
                outcome = self._base_global(goal, run)
            elif step.primitive == "base_approach":
                outcome = self._base_local(goal, run)
            else:
                raise ValueError(f"MoveBase step {step.name}: primitive {step.primitive} is not a base primitive")
            if outcome is not None:
                return outcome
        self._tell_base()
        run.tries = 1
        if self.held is not None and not self._holds(self.held.item, min(self.held.size[:2])):
            return self._grasp_lost(self.held.item, run, f"after moving to {target}", action="MoveBase")
        return run.ok(f"base at {target} ({time.perf_counter() - began:.2f} s)")

    #: (lateral, back) shifts of the base pose for an item after failed picks from there
    #: (the paper: "tried again after updating the pose or changing its base pose")
    BASE_VARIATIONS = ((0.0, 0.0), (0.07, 0.0), (-0.07, 0.0), (0.0, 0.06), (0.12, 0.03), (-0.12, 0.03))

    def _base_goal(self, target: str) -> Pose | None:
        """Where to stand for ``target``: an item's reach pose or a furniture's front; after
        failed picks of the item, shifted sideways or back (another arm posture)."""
        lateral, back = self.BASE_VARIATIONS[self._pick_failures.get(target, 0) % len(self.BASE_VARIATIONS)]
        try:
            return ps.base_pose_for_target(self.kb, target, self.base_model, lateral=lateral, back=back)
        except (ValueError, KeyError, TypeError):
            return None

    def _staging(self, goal: Pose) -> np.ndarray:
        """The global-mode goal: in front of the final pose, far enough for the disc model."""
        yaw = goal.yaw
        backward = -np.array([math.cos(yaw), math.sin(yaw)])
        planner = self._base_planner()
        xy = np.asarray(goal.position[:2])
        for k in range(0, 20):
            candidate = xy + backward * 0.05 * k
            if planner.is_valid(candidate[0], candidate[1]):
                return np.array([candidate[0], candidate[1], yaw])
        return np.array([xy[0], xy[1], yaw])

    def _base_planner(self) -> BasePlanner:
        footprints, lo, hi = [], np.array([-5.0, -5.0]), np.array([5.0, 5.0])
        for furniture_id in self._furniture_ids():
            f = ps.furniture_of(self.kb, furniture_id)
            footprints.append(Footprint(f.pose.position[0], f.pose.position[1], f.pose.yaw, f.size[0], f.size[1],
                                        body=self.scene.body_of(furniture_id)))
            corner = np.asarray(f.pose.position[:2])
            lo, hi = np.minimum(lo, corner - 3.0), np.maximum(hi, corner + 3.0)
        base = np.asarray(self.robot.base_pose().position[:2])
        lo, hi = np.minimum(lo, base - 1.0), np.maximum(hi, base + 1.0)
        radius = float(getattr(self.robot, "radius", 0.3))
        return BasePlanner(footprints, radius, (lo[0], hi[0], lo[1], hi[1]), seed=self.seed,
                           time_limit=min(2.0, max(0.5, self.arm.time_limit * 2)))

    def _furniture_ids(self) -> list[str]:
        try:
            return sorted(self.kb.individuals("Furniture"))
        except TypeError:
            return sorted(self.kb.individuals(cls="Furniture"))

    def _base_global(self, goal: Pose, run: _Run) -> Outcome | None:
        began = time.perf_counter()
        planner = self._base_planner()
        start = _xyyaw(self.robot.base_pose())
        staging = self._staging(goal)
        if np.linalg.norm(staging[:2] - start[:2]) < 0.02 and abs(_wrap(staging[2] - start[2])) < 0.02:
            run.add("motion", time.perf_counter() - began)
            return None
        if not planner.is_valid(start[0], start[1]):
            # already close to furniture (the local mode brought it there): back out straight
            result = planner.approach_path(start, staging)
        else:
            result = planner.plan(start, staging)
        run.add("motion", time.perf_counter() - began)
        run.motion("global_navigation", result)
        if not result.solved:
            names = self.arm.names(b for b in result.colliding_at_goal if isinstance(b, int))
            return run.failed(Cause.BASE_BLOCKED, f"MoveBase: no base path to {staging.round(2).tolist()} "
                                                  f"({result.status.name})", names)
        return self._follow_base(result.path, run, phase="global_navigation")

    def _base_local(self, goal: Pose, run: _Run, *, attempts: int = 2) -> Outcome | None:
        """Local mode: a straight line to the goal; once more if the base stopped short
        (base slip, as on the carpet of the paper's demonstration)."""
        planner = self._base_planner()
        for _ in range(attempts):
            began = time.perf_counter()
            start = _xyyaw(self.robot.base_pose())
            if np.linalg.norm(start[:2] - _xyyaw(goal)[:2]) < 0.01 and abs(_wrap(start[2] - goal.yaw)) < 0.02:
                return None
            result = planner.approach_path(start, _xyyaw(goal), radius=0.0)
            run.add("motion", time.perf_counter() - began)
            run.motion("local_approach", result)
            if not result.solved:
                return run.failed(Cause.BASE_BLOCKED, f"MoveBase: the final approach is blocked ({result.status.name})")
            failure = self._follow_base(result.path, run, phase="local_approach")
            if failure is not None:
                return failure
        return None

    def _follow_base(self, path, run: _Run, *, phase: str = "") -> Outcome | None:
        self._ensure_ready(run)
        began = time.perf_counter()
        result = self.base_executor.follow_base_path(path, phase=phase)
        run.add("execution", time.perf_counter() - began)
        status = getattr(getattr(result, "status", None), "name", "SUCCEEDED")
        if status in ("SUCCEEDED", "STOPPED_SHORT"):
            return None  # a short stop is corrected by the local approach (or left to perception)
        contacts = tuple(getattr(result, "contacts", ()))
        self._tell_base()
        return run.failed(Cause.BASE_BLOCKED, f"MoveBase: the base stopped ({status}) on {', '.join(contacts) or '?'}",
                          tuple(c for c in contacts if self._movable(c)))

    def _tell_base(self) -> None:
        _call(self.kb, "set_robot_base", self.robot.base_pose(), self.clock())

    def _ensure_ready(self, run: _Run) -> None:
        """Fold the arm before the base moves (the long motion happens in free space).
        Holding something, the pick already left the arm where it carries the item."""
        if self.held is not None:
            return
        q = np.asarray(self.robot.arm_configuration())
        ready = np.asarray(self.robot.ready_configuration)
        if np.max(np.abs(q - ready)) < 1e-2:
            return
        checker = self.arm.checker(exclude=self._held_ids(), held=self._held_object_model())
        result = self.arm.plan(q, ready, checker)
        run.motion("return_ready", result)
        if result.status is MotionStatus.START_IN_COLLISION:
            # the empty hand rests against something (a neighbour of a released item, a
            # board): back it out along its approach axis first, brushing what it touches
            with checker.preserved_state():
                checker.refresh()
                touching = self.arm.names(checker.colliding_bodies(q))
            if touching and self._back_out(touching, run):
                q = self._arm_q()
                result = self.arm.plan(q, ready, self.arm.checker())
                run.motion("return_ready", result)
        if result.solved:
            self._follow(result.path, run, phase="return_ready")

    # ================================================================= FindObj
    def _find_obj(self, spec: ActionSpec, args: dict, run: _Run) -> Outcome:
        item, place = args["item"], args["place"]
        furniture = ps.furniture_of(self.kb, place)
        key = (item, place)
        attempt = self._look_attempts.get(key, 0)
        mobile = getattr(self.robot, "mobile", True)
        for view in range(self.find_viewpoints if mobile else 1):  # a fixed base: one viewpoint
            run.tries += 1
            if view > 0 or attempt > 0:
                if run.deadline.expired():
                    break
                if mobile:  # a fixed base looks again from where it stands
                    moved = self._move_to_viewpoint(furniture, item, attempt + view, run)
                    if moved is not None:
                        continue
            for point in self._look_points(furniture, item):
                seen = self._look(point, run)
                if item in seen:
                    self._look_attempts[key] = 0
                    return run.ok(f"{item} seen on {place} from view {attempt + view}")
        self._look_attempts[key] = attempt + self.find_viewpoints
        _call(self.kb, "forget_pose", item, self.clock())
        return run.failed(Cause.NOT_FOUND, f"FindObj: {item} not seen on {place} from {run.tries} viewpoints")

    def _look_points(self, furniture: ps.Furniture, item: str) -> list[np.ndarray]:
        """Where to point the camera: the item's believed pose, else each level's centre."""
        levels = furniture.levels or (furniture.size[2],)
        centre = np.asarray(furniture.pose.position[:2])
        points = [np.array([centre[0], centre[1], z + 0.08]) for z in levels]
        pose = _safe(lambda: self.kb.pose_of(item))
        if pose is not None:  # where it was seen last, then every level (it may have moved)
            points.insert(0, np.asarray(pose.position))
        return points

    def _look(self, point, run: _Run, *, frames: int | None = None, only=None) -> set[str]:
        """Perceive around ``point``: the detections of ``frames`` camera frames are fused
        per object (median position, mean yaw about the first) into one KB perception."""
        began = time.perf_counter()
        self.robot.point_camera_at(point)
        frames = self.look_frames if frames is None else int(frames)
        try:
            detections = self.perception.perceive(point, frames=frames, only=only)
        except TypeError:  # a perception without frames: one frame
            detections = self.perception.perceive(point)
        run.add("perception", time.perf_counter() - began)
        by_id: dict[str, list] = {}
        for d in detections:
            by_id.setdefault(d.id, []).append(d)
        for name, group in by_id.items():
            d = group[-1]
            pose = d.pose if len(group) == 1 else _fuse_poses([g.pose for g in group])
            _call(self.kb, "perceive", d.id, d.cls, pose, tuple(d.size), float(d.confidence), float(d.time))
        return set(by_id)

    def _look_closely(self, item: str, run: _Run) -> bool:
        """Before a grasp, from the base pose it is grasped from: perceive the target again
        over several frames (the pose noise of one detection is about the gripper's free
        play around a tall box or bottle). The belief is left as it was when not seen."""
        pose = _safe(lambda: self.kb.pose_of(item))
        if pose is None or self.grasp_look_frames <= 0:
            return False
        seen = self._look(np.asarray(pose.position), run, frames=self.grasp_look_frames, only={item})
        return item in seen

    def _move_to_viewpoint(self, furniture, item, attempt: int, run: _Run) -> Outcome | None:
        pose = _safe(lambda: self.kb.pose_of(item))
        point = pose.position if pose is not None else furniture.pose.position
        goal = ps.viewpoint(furniture, point, attempt, self.base_model)
        failure = self._base_local(goal, run)
        if failure is None:
            self._tell_base()
        return failure

    # ================================================================= PickObject
    def _pick(self, spec: ActionSpec, args: dict, run: _Run) -> Outcome:
        item, place = args["item"], args.get("place", "")
        if self.held is not None:
            return run.failed(Cause.MOTION_FAILED, f"PickObject({item}): the hand already holds {self.held.item}")
        self._look_closely(item, run)
        plan = self._plan_pick(spec, item, place, run)
        outcome = plan if isinstance(plan, Outcome) else self._execute_pick(spec, item, *plan, run)
        if outcome.success:
            self._pick_failures.pop(item, None)
        elif outcome.cause in (Cause.MOTION_FAILED, Cause.OUT_OF_REACH, Cause.GRASP_LOST):
            self._pick_failures[item] = self._pick_failures.get(item, 0) + 1
        return outcome

    def plan_pick(self, item: str, place: str = "") -> tuple[Outcome, dict | None]:
        """Plan (do not execute) a pick of ``item``: the outcome of planning and the motions.

        The benchmark of Table 3 measures exactly this: whether TMI and AM find grasp
        poses and collision-free motions, with how many tries and how much planning time.
        """
        action = Action("PickObject", (getattr(self.robot, "id", "robot_1"), item, place))
        spec = self.library["PickObject"]
        run = _Run(action, fl.Deadline(self.time_limit))
        plan = self._plan_pick(spec, item, place, run)
        if isinstance(plan, Outcome):
            return plan, None
        pose, size, shape, grasp, attempt = plan
        return run.ok(f"planned {item} at yaw {math.degrees(attempt.yaw):.0f} deg"), {
            "grasp": grasp, "yaw": attempt.yaw, "plans": attempt.plans, "goals": attempt.goals,
        }

    def _plan_pick(self, spec: ActionSpec, item: str, place: str, run: _Run):
        """Grasps from the believed cuboid, then the yaw tries; a failure Outcome or the plan."""
        began = time.perf_counter()
        pose = _safe(lambda: self.kb.pose_of(item))
        if pose is None:
            return run.failed(Cause.NOT_FOUND, f"PickObject: the KB believes no pose of {item}; FindObj first")
        size = tuple(float(v) for v in self.kb.size_of(item))
        shape = self._shape_of(item)
        shoulder = self.arm.shoulder()
        grasps = gr.synthesize_grasps(pose, size, shoulder[:2], self.gripper, shape=shape, object_id=item)
        run.add("tmi", time.perf_counter() - began)
        if not grasps:
            return run.failed(Cause.NO_GRASP, grasps.reason)
        support = place or ps.support_of(self.kb, item) or ""
        self._world_signature = tuple(sorted((n, tuple(np.round(p.position, 3)))
                                             for n, p in self._scene_poses().items()))
        tries: list[fl.TryRecord] = []
        for yaw in fl.yaw_schedule(grasps.initial_yaw, max_tries=self.max_tries):
            if run.tries and run.deadline.expired():
                break
            choice = _grasp_for_yaw(grasps, yaw, shoulder)
            if choice is None:
                continue
            grasp, offset = choice
            run.tries += 1
            attempt = self._plan_pick_try(spec, item, support, pose, grasp, offset, run)
            tries.append(attempt.record)
            if attempt.record.stage == "ok":
                return pose, size, shape, grasp, attempt
        occluders = self._occluders(item)
        diagnosis = fl.classify_motion_failures(item, tries, occluders=occluders, timed_out=run.deadline.expired())
        return run.failed(diagnosis.cause, f"PickObject: {diagnosis.message}", diagnosis.objects)

    def _shape_of(self, item: str) -> str:
        lookup = self.shape_lookup or getattr(self.kb, "shape_of", None)
        shape = _safe(lambda: lookup(item)) if lookup is not None else None
        return shape if shape in ("box", "cylinder") else "box"

    def _occluders(self, item: str) -> tuple[str, ...]:
        answers = _safe(lambda: self.kb.ask("occludes", "X", item)) or []
        return tuple(sorted({a["X"] for a in answers if a.get("X") and a["X"] != item}))

    #: downward tilts of the approach tried after the level hand (radians): a short object
    #: deep in a shelf leaves no room under a level wrist (it would rest on the board)
    PICK_PITCHES = (0.0, math.radians(30.0), math.radians(40.0))
    #: items at least this tall are also tried grasped ``TALL_RAISE`` of their height above the centre
    TALL_ITEM_M, TALL_RAISE = 0.18, 0.2
    #: the pregrasp leaves the fingertips this far outside the furniture's front
    PREGRASP_OUTSIDE = 0.03
    PREGRASP_MIN, PREGRASP_MAX, PREGRASP_MAX_TILTED = 0.10, 0.30, 0.20

    def _plan_pick_try(self, spec, item, support, pose, grasp, offset, run) -> _Try:
        """Goal poses of one try, IK for each, then a plan for every arm step (nothing moves).

        The hand variants of a yaw: level first, then tilted downward; each with the hand
        turned either way about its approach axis. The pregrasp lies outside the
        furniture's front, so the OMPL motion ends in free space and only the straight
        (Cartesian) approach enters the shelf; a deep (back-row) target is reached through
        the gap its front neighbour left.
        """
        attempt = _Try(yaw=grasp.approach_yaw + offset)
        records = []
        height = float(self.kb.size_of(item)[2]) if _safe(lambda: self.kb.size_of(item)) else 0.0
        variants = [(pitch, 0.0) for pitch in self.PICK_PITCHES]
        if height >= self.TALL_ITEM_M:  # a tall item: also held higher up (the wrist clears the board below)
            variants.append((0.0, self.TALL_RAISE * height))
        centre_grasp = grasp
        support_furniture = _safe(lambda: ps.furniture_of(self.kb, support)) if support else None
        for pitch, raise_by in variants:
            grasp = centre_grasp if not raise_by else replace(
                centre_grasp, gcp=tuple(float(v) for v in np.asarray(centre_grasp.gcp) + raise_by * _WORLD_Z))
            for flip in (False, True):
                if records and run.deadline.expired():
                    break
                key = self._ik_key(item, pose, grasp, offset, pitch, flip) + (round(raise_by, 3),)
                known = self._ik_failures.get(key)
                if known is not None:  # this variant's IK already failed in this very state
                    records.append(known)
                    continue
                pre = self._pregrasp_distance(support, grasp, offset)
                if pitch and _board_above(support_furniture, grasp.gcp[2]):
                    # a tilted hand enters from nearer: farther out it would meet the board above
                    pre = min(pre, self.PREGRASP_MAX_TILTED)
                grasp_ee = gr.grasp_pose(grasp, offset, flip=flip, pitch=pitch)
                # a tilted hand still enters level (just above the grasp height): along its
                # own axis it would come down from near the board above
                entry = np.asarray(grasp.gcp) - pre * gr.horizontal_gad(grasp, offset) + (0.02 if pitch else 0.0) * _WORLD_Z
                goals = {
                    "pregrasp": Pose(tuple(float(v) for v in entry), grasp_ee.orientation),
                    "grasp": grasp_ee,
                    "lift": gr.lift_pose(grasp, 0.03, offset, flip=flip, pitch=pitch),
                    "postgrasp": gr.postgrasp_pose(grasp, 0.03, pre, offset,
                                                   flip=flip, pitch=pitch),
                }
                held = self.arm.held(item, goals["grasp"], pose)
                record = self._plan_steps(spec, attempt, goals, item=item, support=support, held=held, run=run)
                records.append(record)
                if record.stage == "ok":
                    attempt.record = record
                    return attempt
                if record.stage in ("ik", "ik_collision"):
                    self._ik_failures[key] = record
                if record.stage == "plan":
                    break  # the goals are fine, the motion is not: the other turn will not help
        attempt.record = _merge_records(attempt.yaw, records)
        return attempt

    def _ik_key(self, item, pose, grasp, offset, pitch, flip):
        """What an IK verdict depends on: the robot's base, the target's and every other
        body's believed pose, the hand variant. The same key means the same answer."""
        base = _xyyaw(self.robot.base_pose())
        world = getattr(self, "_world_signature", ())
        return (item, tuple(np.round(pose.position, 3)), round(pose.yaw, 2), grasp.face, round(offset, 3),
                round(pitch, 3), flip, tuple(np.round(base, 3)), self.held.item if self.held else "", world)

    def _scene_poses(self) -> dict:
        """The KB's believed item poses (the obstacles the IK checks against come from the
        scene, which follows what was perceived and moved)."""
        poses = {}
        names = _safe(lambda: sorted(self.kb.individuals("Item")))
        if names is None:
            names = _safe(lambda: sorted(self.kb.individuals(cls="Item"))) or []
        for name in names:
            pose = _safe(lambda n=name: self.kb.pose_of(n))
            if pose is not None:
                poses[name] = pose
        return poses

    def _pregrasp_distance(self, support: str, grasp: gr.Grasp, offset: float) -> float:
        """How far the pregrasp backs off from the GCP: the fingertips outside the front
        face of the furniture the target stands on (at least ``PREGRASP_MIN``)."""
        furniture = _safe(lambda: ps.furniture_of(self.kb, support)) if support else None
        if furniture is None:
            return self.PREGRASP_MIN
        h = gr.horizontal_gad(grasp, offset)[:2]
        into = -float(h @ ps.front_normal(furniture))  # cosine between the approach and the inward normal
        if into < 0.3:
            return self.PREGRASP_MIN
        depth = furniture.front_x - float(ps.local_xy(furniture, grasp.gcp)[0])
        return float(np.clip(depth / into + self.PREGRASP_OUTSIDE, self.PREGRASP_MIN, self.PREGRASP_MAX))

    def _plan_steps(self, spec, attempt: _Try, goals: dict, *, item, support, held, run) -> fl.TryRecord:
        """IK for every goal of a try and a motion plan between consecutive goals."""
        began = time.perf_counter()
        yaw = attempt.yaw
        q = self._arm_q()
        previous_goal = None
        plans = {}
        for step in spec.steps_with("arm_plan"):
            if run.deadline.expired():  # the action's time limit bounds every try
                run.add("motion", time.perf_counter() - began)
                return fl.TryRecord(yaw, "plan", step.name, "TIMEOUT", (), 0.0, self.max_reach)
            exclude = [item] if step.near or step.held else []
            if step.held and step.near and support:
                exclude.append(support)
            if step.held and not step.near and held is not None:
                checker = self.arm.held_checker(q, exclude=exclude + self._held_ids(), held=held,
                                                margin=self.held_margin)
            else:
                checker = self.arm.checker(exclude=exclude + self._held_ids(), held=held if step.held else None)
            if step.near and step.goal != "ready":
                # the short cautious motion into clutter: a straight line of the hand
                result = self.arm.cartesian(q, goals[step.goal], checker)
                if result.solved:
                    goal_q = result.path[-1]
            else:
                if step.goal == "ready":
                    goal_q = np.asarray(self.robot.ready_configuration, float)
                    if step.held and held is not None:
                        goal_q = self._carry_configuration(checker, q, goal_q)
                else:
                    seeds = [q] + ([previous_goal] if previous_goal is not None else [])
                    answer = self.arm.ik(goals[step.goal], checker, seeds=seeds)
                    if answer.q is None:
                        run.add("motion", time.perf_counter() - began)
                        point = goals[step.goal].position
                        stage = "ik_collision" if answer.reachable else "ik"
                        blockers = self.arm.movable_blockers(answer, self._movable, ignore=(item,))
                        run.motion(step.name, _Status("NO_IK" if not answer.reachable else "GOAL_IN_COLLISION"),
                                   yaw_deg=math.degrees(yaw), blockers=list(blockers))
                        return fl.TryRecord(yaw, stage, step.name, "NO_IK" if stage == "ik" else "GOAL_IN_COLLISION",
                                            blockers, self.arm.reach_to(point), self.max_reach)
                    goal_q = answer.q
                result = self.arm.plan(q, goal_q, checker, time_limit=run.deadline.remaining())
            hit = sorted(self.arm.names(result.colliding_at_goal)) + (
                ["self"] if self.robot.body in getattr(result, "colliding_at_goal", ()) else [])
            run.motion(step.name, result, yaw_deg=math.degrees(yaw), **({"colliding": hit} if hit else {}))
            if not result.solved:
                run.add("motion", time.perf_counter() - began)
                blockers = tuple(n for n in self.arm.names(result.colliding_at_goal) if self._movable(n) and n != item)
                stage = "ik" if result.status is MotionStatus.NO_IK else "plan"
                point = goals[step.goal].position if step.goal in goals else self.robot.ee_pose().position
                return fl.TryRecord(yaw, stage, step.name, result.status.name, blockers,
                                    self.arm.reach_to(point), self.max_reach)
            plans[step.name] = result
            previous_goal = goal_q
            q = goal_q
        attempt.goals = {**goals, "support": support}
        attempt.plans = plans
        run.add("motion", time.perf_counter() - began)
        return fl.TryRecord(yaw, "ok")

    #: where the hand carries an object when the folded ready configuration cannot take
    #: it (a tall object hits the robot's body): (x, y, z) in the base frame, hand level
    CARRY_POINTS = ((0.40, 0.0, 1.10), (0.45, 0.0, 1.0), (0.35, 0.0, 1.20), (0.45, 0.0, 1.20), (0.50, 0.0, 1.10))

    def _carry_configuration(self, checker, q, ready):
        """Ready if it is free with the object in hand, else a carry pose close to the body
        at a height above counters, hand level and pointing forward as when grasping."""
        with checker.preserved_state():
            checker.refresh()
            if not checker.colliding_bodies(ready):
                return ready
        base = self.robot.base_pose()
        for point in self.CARRY_POINTS:
            position = base.transform_point(point)
            for turn in (0.0, math.pi):
                goal = Pose(tuple(float(v) for v in position), _hand_forward(base, turn))
                answer = self.arm.ik(goal, checker, seeds=[q, ready])
                if answer.q is not None:
                    return answer.q
        return ready

    def _movable(self, individual: str) -> bool:
        """Items can be relocated; furniture and the robot cannot (they never 'block')."""
        if individual in (getattr(self.robot, "id", ""), getattr(self.robot, "hand_id", "")):
            return False
        return not ps._is_furniture(self.kb, individual)

    def _execute_pick(self, spec, item, pose, size, shape, grasp, attempt: _Try, run: _Run) -> Outcome:  # noqa: PLR0913
        began = time.perf_counter()
        grasp_ee = attempt.goals["grasp"]
        support = attempt.goals.get("support", "")
        for step in spec.steps:
            if step.primitive == "arm_plan":
                allowed = (item, support) if step.near or step.held else ()
                result = self.arm_executor.follow_arm_path(attempt.plans[step.name].path,
                                                           **self._follow_kwargs(allowed, phase=step.name))
                failure = self._execution_failure(step.name, item, result, run, began, support=support)
                if failure is not None and step.held and self.held is not None \
                        and failure.cause in (Cause.BLOCKED_BY, Cause.MOTION_FAILED) and self._holds(item, grasp.width):
                    if self._free_and_carry(item, support, attempt, failure.objects, run):
                        break  # stopped on a neighbour while carrying it out: freed, then home
                    if self._over(support):
                        return self._let_go(item, failure, run)
                    # the hand does hold it (stuck): the planner must know to put it down
                    self._tell_held(item)
                    return failure
                if failure is not None:
                    return failure
            elif step.primitive == "gripper_close":
                self.arm_executor.close_gripper()
                # the hand now holds the item: it moves with the hand from here on
                self.held = HeldState(item, grasp_ee.inverse().compose(pose), size, shape, pose)
            elif step.primitive == "check_grasp":
                if not self._holds(item, grasp.width):
                    run.add("execution", time.perf_counter() - began)
                    return self._grasp_lost(item, run, "after closing the gripper")
        run.add("execution", time.perf_counter() - began)
        if not self._holds(item, grasp.width):
            return self._grasp_lost(item, run, "after lifting it")
        self._tell_held(item)
        return run.ok(f"picked {item} at yaw {math.degrees(attempt.yaw):.0f} deg after {run.tries} tries")

    def _tell_held(self, item: str) -> None:
        """Observation: the hand holds ``item`` (closed on it)."""
        now = self.clock()
        _call(self.kb, "grasped", item, self.robot.hand_id, now)
        _call(self.kb, "set_hand", True, float(self.robot.gripper_opening()), now)

    def _over(self, furniture_id: str) -> bool:
        """Whether the hand is over ``furniture_id``'s footprint (letting go there sets the
        item down on it rather than dropping it on the floor)."""
        furniture = _safe(lambda: ps.furniture_of(self.kb, furniture_id)) if furniture_id else None
        if furniture is None:
            return False
        local = ps.local_xy(furniture, self.robot.ee_pose().position)
        return abs(local[0]) < 0.5 * furniture.size[0] and abs(local[1]) < 0.5 * furniture.size[1]

    def _let_go(self, item: str, failure: Outcome, run: _Run) -> Outcome:
        """Stuck holding ``item`` in the furniture it came from: open the hand there (the
        item stays on its support), back the empty hand out and fold the arm, so the
        robot can move again; the item's pose is unknown until perceived again."""
        self.held = None
        _safe(self.arm_executor.open_gripper)
        self._tell_not_held(item)
        self._back_out(item, run)
        self._ensure_ready(run)
        return run.failed(Cause.MOTION_FAILED, f"{failure.message}; no way out holding {item}: let go of it "
                                               f"and backed out", failure.objects)

    def _free_and_carry(self, item: str, support: str, attempt: _Try, touching, run: _Run) -> bool:
        """Holding ``item`` after a safety stop on the way out: to the carry pose, and if
        the arm cannot plan from where it stopped (the item still touches the neighbour or
        the board), first a straight line of the hand out to the postgrasp pose, brushing
        what it touches. Whether the item is now carried clear of the furniture."""
        if self._carry_home(run, allowed=tuple(touching)):
            return True
        goal = attempt.goals.get("postgrasp")
        if goal is None:
            return False
        brushed = tuple(dict.fromkeys([*touching, *([support] if support else [])]))
        q = self._arm_q()
        checker = self.arm.checker(exclude=[*brushed, *self._held_ids()], held=self._held_object_model())
        if not self._run_motion("escape", self.arm.cartesian(q, goal, checker), run, allowed=brushed):
            return False
        return self._carry_home(run, allowed=brushed)

    def _run_motion(self, kind: str, result, run: _Run, *, allowed=()) -> bool:
        """Record a planned motion and, if it was found, execute it; whether it ran through."""
        run.motion(kind, result)
        return result.solved and self._follow(result.path, run, allowed, phase=kind)

    def _follow(self, path, run: _Run, allowed=(), *, phase: str = "") -> bool:
        """Execute an arm path (timed as execution); whether it ran through without a stop."""
        began = time.perf_counter()
        outcome = self.arm_executor.follow_arm_path(path, **self._follow_kwargs(allowed, phase=phase))
        run.add("execution", time.perf_counter() - began)
        return getattr(getattr(outcome, "status", None), "name", "SUCCEEDED") == "SUCCEEDED"

    def _arm_q(self) -> np.ndarray:
        """The arm's configuration clipped to the joint limits: after tracking a path that
        ended at a limit the arm may rest a hair beyond it, which the planner would call an
        invalid start (START_IN_COLLISION)."""
        return np.clip(np.asarray(self.robot.arm_configuration(), float), *self.arm.limits)

    def _execution_failure(self, step: str, item: str, result, run: _Run, began: float, *,
                           support: str = "") -> Outcome | None:
        """Turn a failed arm execution into a cause: a drop is GRASP_LOST, a safety stop on
        contact is BLOCKED_BY the bodies hit (perceive again, relocate or retry)."""
        status = getattr(getattr(result, "status", None), "name", "SUCCEEDED")
        if status == "SUCCEEDED" or result is None:
            return None
        run.add("execution", time.perf_counter() - began)
        run.motions.append({"kind": f"execute_{step}", "status": status, "time_s": float(getattr(result, "duration_s", 0.0)),
                            "checks": 0, "planner": "", "contacts": list(getattr(result, "contacts", ()))})
        if status == "DROPPED":
            action = "ReleaseObject" if run.action.name.startswith("Release") else "PickObject"
            return self._grasp_lost(self.held.item if self.held else item, run, f"during {step}", action=action)
        contacts = tuple(c for c in getattr(result, "contacts", ()) if self._movable(c) and c != item)
        # carrying the item, backing off may brush the furniture it came from
        self._retrace(result, run, also_allowed=(support,) if support and self.held is not None else ())
        self._recover_arm(run)
        if contacts:
            return run.failed(Cause.BLOCKED_BY, f"{step}: the arm stopped on contact with {', '.join(contacts)}", contacts)
        return run.failed(Cause.MOTION_FAILED, f"{step}: execution failed ({status}: {getattr(result, 'message', '')})")

    def _retrace(self, result, run: _Run, also_allowed=()) -> None:
        """After a safety stop, back along the part of the path already run (it was free
        when planned) so that the arm, and what it carries, no longer touches anything."""
        back = (getattr(result, "details", None) or {}).get("retrace")
        if not back:
            return
        began = time.perf_counter()
        allowed = tuple(getattr(result, "contacts", ())) + tuple(also_allowed)
        outcome = _safe(lambda: self.arm_executor.follow_arm_path(back, **self._follow_kwargs(allowed, phase="retrace")))
        run.add("execution", time.perf_counter() - began)
        run.motions.append({"kind": "retrace", "status": getattr(getattr(outcome, "status", None), "name", "?"),
                            "time_s": float(getattr(outcome, "duration_s", 0.0)), "checks": 0, "planner": ""})

    def _carry_home(self, run: _Run, allowed=()) -> bool:
        """Holding the item after a safety stop (retraced off the contact): plan again, with
        the held object's margin, to where the hand carries it. Whether that worked."""
        q = self._arm_q()
        held = self._held_object_model()
        if held is None:
            return False
        checker = self.arm.held_checker(q, exclude=self._held_ids(), held=held, margin=self.held_margin)
        goal = self._carry_configuration(checker, q, np.asarray(self.robot.ready_configuration, float))
        result = self.arm.plan(q, goal, checker, time_limit=max(0.2, run.deadline.remaining()))
        # ``allowed``: what the item touched where it stopped (the plan leaves it at once)
        return self._run_motion("carry_home", result, run, allowed=allowed)

    def _recover_arm(self, run: _Run) -> None:
        """After a safety stop: back to the ready configuration if a path exists."""
        try:
            self._ensure_ready(run)
        except Exception:  # noqa: BLE001 - recovery is best effort; the failure is reported anyway
            pass

    def _holds(self, item: str, width: float) -> bool:
        """The paper reads the gripper's joint values; the executor also says what it holds."""
        opening = float(self.robot.gripper_opening())
        if not fl.gripper_holds(opening, width, min_opening=self.gripper.min_opening * 0.5, slack=0.03):
            return False
        return self._in_hand() == item

    def _in_hand(self) -> str | None:
        """What the executor says the hand holds (its KB id), if anything."""
        held = _safe(self.arm_executor.held_object)
        if held is None:
            return None
        return held if isinstance(held, str) else self.scene.name_of(held)

    def _grasp_lost(self, item: str, run: _Run, when: str, *, action: str = "PickObject") -> Outcome:
        """The hand holds nothing although ``item`` was believed in it: open the hand, tell
        the KB (no longer grasped, pose unknown until perceived again), back the empty
        hand out of the furniture and fold the arm; the cause is GRASP_LOST."""
        opening = float(self.robot.gripper_opening())
        self.held = None
        _safe(self.arm_executor.open_gripper)
        self._tell_not_held(item)
        self._back_out(item, run)
        self._ensure_ready(run)
        return run.failed(Cause.GRASP_LOST, f"{action}: {item} is not in the hand {when} (opening {opening:.3f} m)",
                          (item,))

    def _tell_not_held(self, item: str) -> None:
        """Observation: the hand is empty. The KB stops believing ``item`` is grasped (a
        Releasing event without a pose drops its pose belief too), the hand is open."""
        now = self.clock()
        believed = _safe(lambda: self.kb.ask("grasped_by", item, "H")) or []
        holding = (_safe(lambda: self.kb.hand_state()) or {}).get("holding")
        if believed or holding == item:
            _call(self.kb, "released", item, self.robot.hand_id, now)
        else:
            _call(self.kb, "forget_pose", item, now)
        _call(self.kb, "set_hand", False, float(self.robot.gripper_opening()), now)

    #: how far the empty hand backs out along its approach axis after losing the item
    BACK_OUT_M = 0.15

    def _back_out(self, touching: str | tuple[str, ...], run: _Run) -> bool:
        """After a slip the open hand may still be around the item in the shelf (or rest
        against the bodies named in ``touching``): a straight line back along the approach
        axis (and a little up), brushing them, before folding the arm. Whether it backed out."""
        touching = (touching,) if isinstance(touching, str) else tuple(touching)
        q = self._arm_q()
        ready = np.asarray(self.robot.ready_configuration, float)
        if np.max(np.abs(q - ready)) < 1e-2:
            return False
        ee = self.robot.ee_pose()
        approach = ee.matrix()[:3, 2].copy()
        approach[2] = 0.0
        norm = float(np.linalg.norm(approach))
        if norm < 1e-6:
            return False
        back = -approach / norm
        checker = self.arm.checker(exclude=list(touching))
        for distance, up in ((self.BACK_OUT_M, 0.01), (0.10, 0.0), (0.06, 0.0)):
            goal = Pose(tuple(np.asarray(ee.position) + distance * back + up * _WORLD_Z), ee.orientation)
            result = self.arm.cartesian(q, goal, checker)
            run.motion("back_out", result)
            if result.solved:
                self._follow(result.path[1:] or result.path, run, touching, phase="back_out")
                return True
        return False

    # ================================================================= ReleaseObject
    def _release(self, spec: ActionSpec, args: dict, run: _Run) -> Outcome:
        item, place = args["item"], args["place"]
        began = time.perf_counter()
        if self.held is None or self.held.item != item:
            holding = self.held.item if self.held else "nothing"
            if self._in_hand() != item:
                # the KB may still believe it held: it is not
                self._tell_not_held(item)
            return run.failed(Cause.GRASP_LOST, f"ReleaseObject: expected to hold {item}, the hand holds {holding}",
                              (item,))
        if not self._holds(item, min(self.held.size[:2])):
            return self._grasp_lost(item, run, "before releasing it", action="ReleaseObject")
        furniture = ps.furniture_of(self.kb, place)
        if self._is_container(place):  # a basket: drop it in from just above the rim
            slots = self._drop_points(furniture, place)
        else:
            slots = self._slots(furniture, item, keep_clear=args.get("beneficiary", ""))
        run.add("tmi", time.perf_counter() - began)
        if not slots:
            return run.failed(Cause.RELEASE_FAILED, f"ReleaseObject: no empty slot for {item} on {place}")
        shoulder = self.arm.shoulder()
        world_from_ee = self.robot.ee_pose()
        tries: list[fl.TryRecord] = []
        for slot in slots[:3]:
            heading = math.atan2(slot[1] - shoulder[1], slot[0] - shoulder[0])
            for yaw in fl.yaw_schedule(heading, max_tries=self.max_tries):
                if run.tries and run.deadline.expired():
                    break
                run.tries += 1
                attempt = self._plan_release_try(spec, item, place, slot, yaw, world_from_ee, run)
                tries.append(attempt.record)
                if attempt.record.stage == "ok":
                    return self._execute_release(spec, item, place, attempt, run)
        diagnosis = fl.classify_motion_failures(item, tries, timed_out=run.deadline.expired())
        return run.failed(diagnosis.cause, f"ReleaseObject: {diagnosis.message}", diagnosis.objects)

    def _slots(self, furniture: ps.Furniture, item: str, keep_clear: str = "") -> list[np.ndarray]:
        """Empty slots for the held item, reachable ones first; with ``keep_clear`` (the
        item a relocation makes room for) never in the corridor in front of that item."""
        slots = self._empty_slots(furniture, item)
        beneficiary = _safe(lambda: self.kb.pose_of(keep_clear)) if keep_clear else None
        if beneficiary is None:
            return slots
        b = ps.local_xy(furniture, beneficiary.position)
        b_size = _safe(lambda: self.kb.size_of(keep_clear)) or (0.08, 0.08, 0.1)
        b_floor = beneficiary.position[2] - 0.5 * b_size[2]
        half = 0.5 * max(b_size[:2]) + 0.5 * math.hypot(*self.held.size[:2]) + 0.04

        def in_corridor(point) -> bool:
            local = ps.local_xy(furniture, point)
            return abs(point[2] - b_floor) < 0.05 and abs(local[1] - b[1]) < half and local[0] > b[0] - half

        return [p for p in slots if not in_corridor(p)]

    def _is_container(self, place: str) -> bool:
        """Whether ``place`` is a Basket (items are dropped into it, not set down on it)."""
        cls = (_safe(lambda: self.kb.furniture_info(place)) or {}).get("class", "")
        ontology = getattr(self.kb, "ontology", None)
        is_subclass = getattr(ontology, "is_subclass", None)
        return bool(cls) and (cls == "Basket" or bool(is_subclass and _safe(lambda: is_subclass(cls, "Basket"))))

    def _drop_points(self, furniture: ps.Furniture, place: str) -> list[np.ndarray]:
        """Points over the basket's inside, just above its rim (and above what lies in it),
        away from the items believed in it; ``_plan_release_try`` takes each as the point
        where the item's bottom is let go (as a slot's surface point)."""
        inside = [a.get("A") for a in (_safe(lambda: self.kb.ask("inside", "A", place)) or [])]
        occupied = []
        for other in inside:
            pose, size = _safe(lambda o=other: self.kb.pose_of(o)), _safe(lambda o=other: self.kb.size_of(o))
            if pose is not None and size is not None:
                occupied.append((pose.position[0], pose.position[1], pose.position[2] + 0.5 * size[2],
                                 0.5 * math.hypot(size[0], size[1])))
        return ps.drop_points(furniture, self.held.size, occupied=occupied, prefer_xy=self.arm.shoulder())

    def _empty_slots(self, furniture: ps.Furniture, item: str) -> list[np.ndarray]:
        # the slot must take the item at any approach yaw: ask for its footprint's diagonal square
        sx, sy, sz = self.held.size
        diagonal = math.hypot(sx, sy) if self.held.shape == "box" else max(sx, sy)
        size = [diagonal, diagonal, sz]
        answers = _safe(lambda: self.kb.ask("empty_slot", furniture.id, size, "P")) or []
        points = [np.asarray(a["P"], float) for a in answers if "P" in a]
        reachable = [p for p in points if self.arm.reach_to(p) <= self.max_reach - 0.1]
        return ps.choose_slot(furniture, reachable or points, prefer_xy=self.arm.shoulder())

    def _plan_release_try(self, spec, item, place, slot, yaw, world_from_ee: Pose, run) -> _Try:
        """The item at the slot with the hand approaching along ``yaw``; mirrors the pick."""
        attempt = _Try(yaw=yaw)
        # put the item down as it stood when picked (upright), turned about the vertical so
        # that the hand approaches along ``yaw``; the hand-item relation stays the grasp's
        item_at_pick = self.held.picked_at or world_from_ee.compose(self.held.ee_from_item)
        ee_at_pick = item_at_pick.compose(self.held.ee_from_item.inverse())
        turn = _yaw_pose(_wrap(yaw - _approach_yaw(ee_at_pick)))
        rotated = Pose((0.0, 0.0, 0.0), turn.compose(Pose((0, 0, 0), item_at_pick.orientation)).orientation)
        # empty_slot/3 answers the surface point; the item's centre is half its height above
        centre_z = float(slot[2]) + 0.5 * self.held.size[2] + self.release_drop
        item_goal = Pose((float(slot[0]), float(slot[1]), centre_z), rotated.orientation)
        release = item_goal.compose(self.held.ee_from_item.inverse())
        gad = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        back = self._prerelease_distance(place, item_goal, gad)
        goals = {
            "prerelease": Pose(tuple(np.asarray(release.position) - back * gad + self.release_above * _WORLD_Z),
                               release.orientation),
            "release": release,
            "retreat": Pose(tuple(np.asarray(release.position) - 0.10 * gad), release.orientation),
        }
        if self._is_container(place):  # dropped: the open hand rises off the falling item first
            goals["retreat"] = Pose(tuple(np.asarray(release.position) + 0.10 * _WORLD_Z), release.orientation)
        attempt.goals = {**goals, "item_goal": item_goal}
        held_model = self.arm.held(item, release, item_goal)
        record = self._plan_steps(spec, attempt, goals, item=item, support=place, held=held_model, run=run)
        attempt.goals["item_goal"] = item_goal
        attempt.record = record
        return attempt

    PRERELEASE_MIN, PRERELEASE_MAX = 0.10, 0.30

    def _prerelease_distance(self, place: str, item_goal: Pose, gad: np.ndarray) -> float:
        """How far the prerelease backs off from the release along the approach: the whole
        carried item outside the furniture's front (a large box half inside the shelf at
        the end of the free-space motion grazes the boards), at least ``PRERELEASE_MIN``."""
        furniture = _safe(lambda: ps.furniture_of(self.kb, place)) if place else None
        if furniture is None or self._is_container(place) or self.held is None:
            return self.PRERELEASE_MIN
        slot_floor = float(item_goal.position[2]) - 0.5 * self.held.size[2]
        if not _board_above(furniture, slot_floor):  # an open top (a counter): nothing to graze above
            return self.PRERELEASE_MIN
        into = -float(gad[:2] @ ps.front_normal(furniture))
        if into < 0.3:
            return self.PRERELEASE_MIN
        depth = furniture.front_x - float(ps.local_xy(furniture, item_goal.position)[0])
        # the item's extent along the approach (its footprint's half diagonal bounds it)
        half = 0.5 * math.hypot(*self.held.size[:2])
        return float(np.clip((depth + half) / into + self.PREGRASP_OUTSIDE, self.PRERELEASE_MIN, self.PRERELEASE_MAX))

    def _execute_release(self, spec, item, place, attempt: _Try, run: _Run) -> Outcome:
        began = time.perf_counter()
        intended = attempt.goals["item_goal"]
        opened = False
        for step in spec.steps:
            if step.primitive == "arm_plan":
                allowed = (item, place) if step.near else ()
                path = attempt.plans[step.name].path
                if opened:  # the item now stands in the slot: plan around where it really is
                    path = self._replan_after_release(step, item, attempt, run) or path
                result = self.arm_executor.follow_arm_path(path, **self._follow_kwargs(allowed, phase=step.name))
                failure = self._execution_failure(step.name, item, result, run, began, support=place)
                if failure is not None and not opened:
                    if self.held is not None and self._holds(item, min(self.held.size[:2])):
                        # still carrying it: to the carry pose, clear of what it touched, so
                        # that the base can move and the release be tried again
                        self._carry_home(run, allowed=tuple(getattr(result, "contacts", ())) + (place,))
                    return failure
                if failure is not None:
                    # the item is already down; the empty hand stopped on its way out (it
                    # backed off and folded as best it could): whether the release worked
                    # is for perception to say, the stop itself does not undo it
                    return self._check_release(item, place, intended, run)
            elif step.primitive == "gripper_open":
                self.arm_executor.open_gripper()
                self.held = None
                opened = True
                now = self.clock()
                # believed where it was let go (on a surface) until the check perceives it
                where = {} if self._is_container(place) else {"pose": intended}
                _call(self.kb, "released", item, self.robot.hand_id, now, **where)
                _call(self.kb, "set_hand", False, float(self.robot.gripper_opening()), now)
            elif step.primitive == "check_release":
                run.add("execution", time.perf_counter() - began)
                return self._check_release(item, place, intended, run)
        run.add("execution", time.perf_counter() - began)
        return run.ok(f"released {item} on {place}")

    def _replan_after_release(self, step, item: str, attempt: _Try, run: _Run):
        """Re-plan a step after the hand let go: the pre-planned path was checked while
        the item was still in the hand, so it does not avoid the item in its slot."""
        began = time.perf_counter()
        q = np.asarray(self.robot.arm_configuration(), float)
        checker = self.arm.checker(exclude=[item] if step.near else [])
        if step.near:
            result = self.arm.cartesian(q, attempt.goals[step.goal], checker)
        else:
            result = self.arm.plan(q, attempt.plans[step.name].path[-1], checker)
        run.add("motion", time.perf_counter() - began)
        run.motion(f"{step.name}_replanned", result)
        return result.path if result.solved else None

    def _check_release(self, item, place, intended: Pose, run: _Run) -> Outcome:
        """Perceive the slot again: the item must rest where it was released (dropped
        into a basket: anywhere inside it, as the KB's ``inside/2`` says)."""
        if self._is_container(place):
            furniture = ps.furniture_of(self.kb, place)
            floor = furniture.levels[0] if furniture.levels else 0.0
            seen = self._look((intended.position[0], intended.position[1], floor), run)
            if item in seen and _safe(lambda: self.kb.ask("inside", item, place)):
                return run.ok(f"dropped {item} into {place}")
            observed = _safe(lambda: self.kb.pose_of(item)) if item in seen else None
            where = "not seen" if observed is None else f"seen at {np.round(observed.position, 3).tolist()}"
            if observed is None:
                _call(self.kb, "forget_pose", item, self.clock())
            return run.failed(Cause.RELEASE_FAILED, f"ReleaseObject: {item} dropped over {place}, not inside it: "
                                                    f"{where}", (item,))
        expected = np.asarray(intended.position) - np.array([0.0, 0.0, self.release_drop])
        seen = self._look(expected, run)
        observed = _safe(lambda: self.kb.pose_of(item)) if item in seen else None
        if observed is None or not fl.release_ok(expected, observed.position):
            where = "not seen" if observed is None else f"seen at {np.round(observed.position, 3).tolist()}"
            if observed is None:
                _call(self.kb, "forget_pose", item, self.clock())
            return run.failed(Cause.RELEASE_FAILED, f"ReleaseObject: {item} expected at "
                                                    f"{np.round(expected, 3).tolist()} on {place}, {where}", (item,))
        return run.ok(f"released {item} on {place}")

    # ================================================================= helpers
    def _held_ids(self) -> list[str]:
        return [self.held.item] if self.held else []

    def _held_object_model(self):
        if self.held is None:
            return None
        world_from_ee = self.robot.ee_pose()
        return self.arm.held(self.held.item, world_from_ee, world_from_ee.compose(self.held.ee_from_item))

    def _follow_kwargs(self, allowed=(), *, phase: str = "") -> dict:
        """Keywords of an arm execution: the held item, the bodies it may touch, and the
        ``phase`` (the library step or recovery motion it runs, e.g. "postgrasp", "escape")."""
        kwargs = {"phase": phase} if phase else {}
        if self.held is not None:
            kwargs["held"] = self.held.item
        if allowed:
            kwargs["allowed_contacts"] = tuple(allowed)
        return kwargs


# --------------------------------------------------------------------- small helpers
class _Status:
    """A motion 'result' for a failed IK query (no planner ran)."""

    def __init__(self, name: str):
        self.status = type("S", (), {"name": name})()
        self.planning_time_s = 0.0
        self.validity_checks = 0
        self.planner = "ik"


def _merge_records(yaw: float, records: list) -> fl.TryRecord:
    """One record for a yaw from its hand variants: the most informative failure (a plan
    failure over an IK collision over no IK), blockers only when every colliding variant
    names some (a variant that hits only furniture cannot be helped by relocating)."""
    if not records:
        return fl.TryRecord(yaw, "ik", status="NO_IK")
    rank = {"plan": 0, "ik_collision": 1, "ik": 2}
    best = min(records, key=lambda r: rank.get(r.stage, 3))
    colliding = [r for r in records if r.stage in ("ik_collision", "plan")]
    blockers = ()
    if colliding and all(r.blockers for r in colliding):
        names = []
        for r in colliding:
            names += [b for b in r.blockers if b not in names]
        blockers = tuple(names)
    return fl.TryRecord(yaw, best.stage, best.motion, best.status, blockers, best.reach, best.max_reach, best.message)


def _board_above(furniture: ps.Furniture | None, z: float) -> bool:
    """Whether ``furniture`` has a board (or its top) above height ``z`` (a shelf does, a table not)."""
    return furniture is not None and furniture.size[2] > float(z) + 0.02


def _fuse_poses(poses: list[Pose]) -> Pose:
    """One pose from several noisy detections of an item: the median position and the
    mean yaw (each yaw taken within a quarter turn of the first: a cuboid's half-turn
    symmetry)."""
    position = np.median(np.array([p.position for p in poses], float), axis=0)
    first = poses[0].yaw
    yaws = [first + ((p.yaw - first + math.pi / 2) % math.pi - math.pi / 2) for p in poses]
    return Pose.from_xyz_yaw(float(position[0]), float(position[1]), float(position[2]), float(np.mean(yaws)))


def _grasp_for_yaw(grasps: gr.GraspSet, yaw: float, shoulder) -> tuple[gr.Grasp, float] | None:
    """The grasp that reaches approach ``yaw`` with the smallest turn of the hand, if any."""
    best = None
    for g in grasps:
        offset = _wrap(yaw - g.approach_yaw)
        if abs(offset) > g.yaw_range + 1e-9:
            continue
        gad = np.array([math.cos(yaw), math.sin(yaw)])
        if gad @ (np.asarray(g.gcp[:2]) - np.asarray(shoulder[:2])) <= 0:
            continue
        if best is None or abs(offset) < abs(best[1]):
            best = (g, offset)
    return best


def _hand_forward(base: Pose, turn: float) -> tuple[float, float, float, float]:
    """Orientation of a level hand pointing along the base's forward axis (z = forward),
    fingers closing sideways (y horizontal), turned by ``turn`` about the approach axis."""
    forward = base.matrix()[:3, 0]
    side = np.cross([0.0, 0.0, 1.0], forward)
    y_axis = side if turn == 0.0 else -side
    x_axis = np.cross(y_axis, forward)
    return gr.quaternion_from_rotation(np.column_stack([x_axis, y_axis, forward]))


def _approach_yaw(world_from_ee: Pose) -> float:
    z = world_from_ee.matrix()[:3, 2]
    return math.atan2(z[1], z[0])


def _yaw_pose(yaw: float) -> Pose:
    return Pose.from_xyz_yaw(0.0, 0.0, 0.0, yaw)


def _xyyaw(pose: Pose) -> np.ndarray:
    return np.array([pose.position[0], pose.position[1], pose.yaw])


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _arm_offset(robot) -> tuple[float, float]:
    """Where the arm's shoulder sits in the base frame (for base pose computation)."""
    try:
        base = robot.base_pose()
        shoulder = robot.link_pose(robot.arm_joints[1]).position
        local = base.inverse().transform_point(shoulder)
        return (float(local[0]), float(local[1]))
    except Exception:  # noqa: BLE001
        return (0.0, 0.0)


def _safe(fn):
    try:
        return fn()
    except Exception:  # noqa: BLE001 - a belief the KB does not have is simply absent
        return None


def _call(kb, method: str, *args, **kwargs):
    """Write an observation into the KB if it supports that kind of event."""
    fn = getattr(kb, method, None)
    if fn is not None:
        return fn(*args, **kwargs)
    return None
