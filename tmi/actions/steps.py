"""Steps every handler shares: the arm's state, running a path, what the hand holds,
and planning one try's motions (IK for every goal, a motion between consecutive goals).
"""

from __future__ import annotations

import math
import time
from functools import partial
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from core.status import ExecutionStatus
from core.geometry import Pose, quaternion_from_rotation
from motion import MotionStatus

from tmi import failures as fl
from tmi.failures import merge_records  # noqa: F401 - the pick merges its variants' records through here
from tmi import poses as ps
from tmi.actions.arm_room import blocked_room
from tmi.context import ActionRun, TmiContext, TmiMemory
from tmi.lying import held_model

__all__ = [
    "WORLD_Z", "Try", "NoMotion", "arm_q", "at_ready", "follow", "follow_kwargs", "gripper", "held_object_model", "holds",
    "in_hand", "movable", "is_container", "board_above", "tell_base", "tell_held", "plan_steps",
    "carry_configuration", "merge_records", "hand_forward", "succeeded", "furniture", "reach_precheck",
    "path_blockers",
]

WORLD_Z = np.array([0.0, 0.0, 1.0])


@dataclass
class Try:
    """One yaw try of a pick or release: its goal poses, the motions planned, the verdict."""

    yaw: float
    goals: dict[str, Any] = field(default_factory=dict)
    plans: dict[str, Any] = field(default_factory=dict)
    record: fl.TryRecord | None = None


@dataclass(frozen=True)
class NoMotion:
    """A motion 'result' for a failed IK query (no planner ran)."""

    status: MotionStatus
    planning_time_s: float = 0.0
    validity_checks: int = 0
    planner: str = "ik"


def succeeded(result) -> bool:
    """Whether an execution ran through (a missing result is a failure, never success)."""
    return result is not None and result.status is ExecutionStatus.SUCCEEDED


# ------------------------------------------------------------------ the arm and the hand
def arm_q(ctx: TmiContext) -> np.ndarray:
    """The arm's configuration clipped to the joint limits: after tracking a path that
    ended at a limit the arm may rest a hair beyond it, which the planner would call an
    invalid start (START_IN_COLLISION)."""
    return np.clip(np.asarray(ctx.robot.arm_configuration(), float), *ctx.motion.limits)


def at_ready(ctx: TmiContext, q) -> bool:
    ready = np.asarray(ctx.robot.ready_configuration, float)
    return float(np.max(np.abs(np.asarray(q, float) - ready))) < ctx.params.ready_tolerance_rad


def follow_kwargs(memory: TmiMemory, allowed=(), phase: str = "") -> dict:
    kwargs: dict[str, Any] = {"phase": phase}
    if memory.held is not None:
        kwargs["held"] = memory.held.item
    if allowed:
        kwargs["allowed_contacts"] = tuple(allowed)
    return kwargs


def follow(ctx: TmiContext, memory: TmiMemory, path, run: ActionRun, *, allowed=(), phase: str):
    """Execute an arm path (timed as execution); the executor's result."""
    began = time.perf_counter()
    result = ctx.arm_executor.follow_arm_path(path, **follow_kwargs(memory, allowed, phase))
    run.add("execution", time.perf_counter() - began)
    return result


def gripper(ctx: TmiContext, run: ActionRun, *, opening: bool):
    """Open or close the gripper (timed as execution); the executor's result."""
    began = time.perf_counter()
    result = ctx.arm_executor.open_gripper() if opening else ctx.arm_executor.close_gripper()
    run.add("execution", time.perf_counter() - began)
    return result


def held_object_model(ctx: TmiContext, memory: TmiMemory):
    """The held item as the motion planning attaches it to the hand, if anything is held."""
    held, world_from_ee = memory.held, ctx.robot.ee_pose()
    if held is None:
        return None
    return held_model(ctx.motion, held.item, world_from_ee, world_from_ee.compose(held.ee_from_item), held.size,
                      held.shape)


def in_hand(ctx: TmiContext) -> str | None:
    """What the executor says the hand holds (its KB id), if anything."""
    held = ctx.arm_executor.held_object()
    if held is None:
        return None
    return held if isinstance(held, str) else ctx.scene.name_of(held)


def holds(ctx: TmiContext, item: str, width: float) -> bool:
    """The paper reads the gripper's joint values; the executor also says what it holds."""
    opening = float(ctx.robot.gripper_opening())
    if not fl.gripper_holds(opening, width, min_opening=ctx.params.fingers_closed_m, slack=ctx.params.grasp_slack_m):
        return False
    return in_hand(ctx) == item


def movable(ctx: TmiContext, individual: str) -> bool:
    """Items can be relocated; furniture and the robot cannot (they never 'block')."""
    if individual in (ctx.robot.id, ctx.robot.hand_id):
        return False
    return not ctx.kb.furniture_class(individual)


def is_container(ctx: TmiContext, place: str) -> bool:
    """Whether ``place`` is a Basket (items are dropped into it, not set down on it)."""
    return ctx.kb.is_a(ctx.kb.furniture_class(place), "Basket")


def board_above(furniture: ps.Furniture | None, z: float) -> bool:
    """Whether ``furniture`` has a board (or its top) above height ``z`` (a shelf does, a table not)."""
    return furniture is not None and furniture.size[2] > float(z) + 0.02


def furniture(ctx: TmiContext, individual: str) -> ps.Furniture | None:
    """The furniture's model, or None when ``individual`` is not furniture the KB knows."""
    if not individual or not ctx.kb.furniture_class(individual):
        return None
    return ps.furniture_of(ctx.kb.kb, individual)


def tell_base(ctx: TmiContext) -> None:
    ctx.kb.set_robot_base(ctx.robot.base_pose(), ctx.clock())


def tell_held(ctx: TmiContext, item: str) -> None:
    """Observation: the hand holds ``item`` (closed on it)."""
    now = ctx.clock()
    ctx.kb.grasped(item, ctx.robot.hand_id, now)
    ctx.kb.set_hand(True, ctx.robot.gripper_opening(), now)


def hand_forward(base: Pose, turn: float) -> tuple[float, float, float, float]:
    """Orientation of a level hand pointing along the base's forward axis (z = forward),
    fingers closing sideways (y horizontal), turned by ``turn`` about the approach axis."""
    forward = base.matrix()[:3, 0]
    side = np.cross([0.0, 0.0, 1.0], forward)
    y_axis = side if turn == 0.0 else -side
    x_axis = np.cross(y_axis, forward)
    return quaternion_from_rotation(np.column_stack([x_axis, y_axis, forward]))


# ------------------------------------------------------------------ planning a try
def carry_configuration(ctx: TmiContext, checker, q, ready, run: ActionRun):
    """Ready if it is free with the object in hand, else a carry pose close to the body
    at a height above counters, hand level and pointing forward as when grasping."""
    with checker.preserved_state():
        checker.refresh()
        if not checker.colliding_bodies(ready):
            return ready
    base = ctx.robot.base_pose()
    for point in ctx.params.carry_points_m:
        position = base.transform_point(point)
        for turn in (0.0, math.pi):
            goal = Pose(tuple(float(v) for v in position), hand_forward(base, turn))
            answer = _ik(ctx, goal, checker, run, seeds=[q, ready])
            if answer.q is not None:
                return answer.q
    return ready


def _ik(ctx: TmiContext, pose: Pose, checker, run: ActionRun, *, seeds):
    before = checker.checks
    answer = ctx.motion.ik(pose, checker, seeds=seeds, seed=run.query_seed())
    run.charge(checker.checks - before)
    return answer


def _checker_for(ctx: TmiContext, memory: TmiMemory, step, q, *, item: str, support: str, held):
    """The collision checker of one arm step: what it may touch and what it carries."""
    exclude = [item] if step.near or step.held else []
    if step.held and step.near and support:
        exclude.append(support)
    exclude += memory.held_ids()
    if step.held and not step.near and held is not None:
        return ctx.motion.held_checker(q, exclude=exclude, held=held, margin=ctx.params.held_margin_m)
    return ctx.motion.checker(exclude=exclude, held=held if step.held else None)


def plan_steps(ctx: TmiContext, memory: TmiMemory, spec, attempt: Try, goals: dict, *, item: str, support: str,
               held, run: ActionRun) -> fl.TryRecord:
    """IK for every goal of a try and a motion plan between consecutive goals (nothing moves).

    The reach pre-check comes first (``reach_precheck``): a try whose pregrasp or grasp
    has no IK solution from this base pose is known without a planner query."""
    began = time.perf_counter()
    yaw, q, previous_goal, plans = attempt.yaw, arm_q(ctx), None, {}
    reached = None  # the last step that went to an IK goal: (step, its start, its checker)
    try:
        failed, answers = reach_precheck(ctx, memory, spec, goals, q, item=item, support=support, held=held,
                                         yaw=yaw, run=run)
        if failed is not None:
            return failed
        for step in spec.steps_with("arm_plan"):
            if run.exhausted():  # the action's work budget bounds every try
                return fl.TryRecord(yaw, "plan", step.name, MotionStatus.BUDGET_EXHAUSTED.name, (), 0.0, ctx.max_reach)
            known = answers.get(step.name)  # the reach pre-check's (IK answer, checker) of this step
            checker = known[1] if known else _checker_for(ctx, memory, step, q, item=item, support=support, held=held)
            if step.near and step.goal != "ready":
                # the short cautious motion into clutter: a straight line of the hand
                result = ctx.motion.cartesian(q, goals[step.goal], checker)
                if result.status is MotionStatus.NO_IK and reached is not None and not step.held:
                    retried = _on_one_branch(ctx, reached, step, goals, checker, q, run)
                    if retried is not None:
                        run.charge(result.validity_checks)  # the refused approach was work too
                        plans[reached[0].name], q, result = retried
                goal_q = result.path[-1] if result.solved else None
            else:
                goal_q, answer = _goal_configuration(ctx, step, goals, checker, q, previous_goal, held, run,
                                                     known=known[0] if known else None)
                if goal_q is None:
                    return _ik_failure(ctx, step, goals, answer, yaw, item, run, checker=checker)
                result = ctx.motion.plan(q, goal_q, checker, max_checks=run.query_checks(), seed=run.query_seed())
            if not result.solved:
                return _motion_failure(ctx, step, result, goals, checker, q, goal_q, yaw=yaw, item=item, run=run)
            reached = (step, q, checker) if not step.near and step.goal != "ready" else None
            run.motion(step.name, result, yaw_deg=math.degrees(yaw))
            plans[step.name] = result
            previous_goal = q = goal_q
        attempt.goals = {**goals, "support": support}
        attempt.plans = plans
        return fl.TryRecord(yaw, "ok")
    finally:
        run.add("motion", time.perf_counter() - began)


def reach_precheck(ctx: TmiContext, memory: TmiMemory, spec, goals: dict, q, *, item: str, support: str, held,
                   yaw: float, run: ActionRun) -> tuple[fl.TryRecord | None, dict]:
    """Know before trying: IK with collisions of the first free-space goal of a try (the
    pregrasp, the prerelease) from the arm's configuration, and of the goal of the straight
    hand line that follows it (the grasp, the release) from there, before any planner
    query: an unreachable goal costs IK iterations and a few checks, not a planner budget.

    Returns (the failure record naming the check, or None; step name -> (IK answer, checker)
    of the first step: the very query its planning would make)."""
    arm_steps = spec.steps_with("arm_plan")
    if len(arm_steps) < 2 or arm_steps[0].near or arm_steps[0].goal in ("ready", "") or not arm_steps[1].near \
            or arm_steps[1].goal in ("ready", "") or arm_steps[0].goal not in goals or arm_steps[1].goal not in goals:
        return None, {}
    first, line = arm_steps[0], arm_steps[1]
    checker = _checker_for(ctx, memory, first, q, item=item, support=support, held=held)
    answer = _ik(ctx, goals[first.goal], checker, run, seeds=[q])
    if answer.q is None:
        return _ik_failure(ctx, first, goals, answer, yaw, item, run, check=f"reach pre-check ({first.goal})",
                           checker=checker), {}
    line_checker = _checker_for(ctx, memory, line, answer.q, item=item, support=support, held=held)
    before = line_checker.checks
    line_answer = ctx.motion.ik(goals[line.goal], line_checker, seeds=[answer.q], seed=run.side_seed("reach pre-check"))
    run.charge(line_checker.checks - before)
    if line_answer.q is None:
        return _ik_failure(ctx, line, goals, line_answer, yaw, item, run, check=f"reach pre-check ({line.goal})",
                           checker=line_checker), {}
    return None, {first.name: (answer, checker)}


def _motion_failure(ctx, step, result, goals, checker, start_q, goal_q, *, yaw: float, item: str,
                    run: ActionRun) -> fl.TryRecord:
    """The record of a step whose motion was not found, with what stands in its way
    (``path_blockers``); a straight line that cannot be followed (NO_IK: its goal passed the
    reach pre-check) is a ``line`` failure, never "out of reach"."""
    blockers, hits = path_blockers(ctx, step, result, goals, checker, start_q, goal_q, item=item, run=run)
    hit = ctx.motion.hit_names(result.colliding_at_goal) or hits
    run.motion(step.name, result, yaw_deg=math.degrees(yaw), **({"colliding": hit} if hit else {}),
               **({"blockers": list(blockers)} if blockers else {}))
    stage = "line" if result.status is MotionStatus.NO_IK else "plan"
    point = goals[step.goal].position if step.goal in goals else ctx.robot.ee_pose().position
    return fl.TryRecord(yaw, stage, step.name, result.status.name, blockers, ctx.motion.reach_to(point), ctx.max_reach)


#: planner outcomes whose blame is the straight joint line between the step's ends
_NO_PATH = (MotionStatus.BUDGET_EXHAUSTED, MotionStatus.TIMEOUT, MotionStatus.PATH_IN_COLLISION)


def path_blockers(ctx: TmiContext, step, result, goals: dict, checker, start_q, goal_q, *, item: str,
                  run: ActionRun) -> tuple[tuple[str, ...], list[str]]:
    """Blame from the whole motion: (the movable objects in the way of a failed step, the
    names of everything its states hit).

    A straight hand line that collides (into clutter, with the held item) is swept whole:
    every movable object any of its waypoints hits must go for it to run. A planner that
    found no path between two free ends is blamed on the straight joint line between them,
    only where states of it hit movable objects alone (a board in the way says nothing
    about the item beside it). A goal in collision names what it hits, as before."""
    movable_ = partial(movable, ctx)
    line = step.near and step.goal in goals and step.goal != "ready"
    hits: list = []
    if line and result.status in (MotionStatus.PATH_IN_COLLISION, MotionStatus.GOAL_IN_COLLISION):
        before = checker.checks
        hits = ctx.motion.line_hits(start_q, goals[step.goal], checker)
        run.charge(checker.checks - before)
        blockers = ctx.motion.path_blockers(hits, movable_, ignore=(item,), every=True)
    elif not line and goal_q is not None and result.status in _NO_PATH:
        before = checker.checks
        hits = ctx.motion.joint_line_hits(start_q, goal_q, checker, step_rad=ctx.params.blame_step_rad)
        run.charge(checker.checks - before)
        blockers = ctx.motion.path_blockers(hits, movable_, ignore=(item,))
    else:
        blockers = tuple(n for n in ctx.motion.names(result.colliding_at_goal) if movable(ctx, n) and n != item)
    names = sorted({name for bodies in hits for name in ctx.motion.hit_names(bodies)})
    return blockers, names


def _on_one_branch(ctx, reached, step, goals, checker, q, run: ActionRun):
    """(the motion to a new pregrasp, that pregrasp, the straight approach from it) when the
    straight approach from the pregrasp IK gave cannot be followed (the hand line crosses a
    joint limit or a wrist flip: NO_IK), from a pregrasp on the grasp's IK branch
    (``ArmPlanning.ik_approach``); None when there is none. The first pregrasp is kept
    whenever its approach works: it is the one nearest the arm, and what executes then is
    what executed before."""
    previous, start, previous_checker = reached
    before = previous_checker.checks + checker.checks
    pre, grasp = ctx.motion.ik_approach(goals[previous.goal], goals[step.goal], previous_checker, checker,
                                        seeds=[start], seed=run.side_seed("approach ik"))
    run.charge(previous_checker.checks + checker.checks - before)
    if pre.q is None or grasp.q is None or np.allclose(pre.q, q, atol=1e-6):
        return None
    motion = ctx.motion.plan(start, pre.q, previous_checker, max_checks=run.query_checks(),
                             seed=run.side_seed("approach pregrasp"))
    approach = ctx.motion.cartesian(pre.q, goals[step.goal], checker) if motion.solved else None
    if approach is None or not approach.solved:
        run.charge(motion.validity_checks + (approach.validity_checks if approach is not None else 0))
        return None
    run.motion(previous.name, motion, on_one_branch=True)
    return motion, pre.q, approach


def _goal_configuration(ctx, step, goals, checker, q, previous_goal, held, run, *, known=None):
    """The configuration an arm step ends in: ready (or the carry pose), else by IK (the
    reach pre-check's answer ``known`` when it asked the same query); with the IK answer,
    which says why there is none."""
    if step.goal == "ready":
        ready = np.asarray(ctx.robot.ready_configuration, float)
        goal = carry_configuration(ctx, checker, q, ready, run) if step.held and held is not None else ready
        return goal, None
    if known is not None and previous_goal is None:
        return known.q, known
    seeds = [q] + ([previous_goal] if previous_goal is not None else [])
    answer = _ik(ctx, goals[step.goal], checker, run, seeds=seeds)
    return answer.q, answer


def _ik_failure(ctx, step, goals, answer, yaw: float, item: str, run: ActionRun, *, check: str = "",
                checker=None) -> fl.TryRecord:
    """The record of a try whose goal has no IK solution: unreachable, or every solution
    collides (then the movable bodies it hits are the blockers); ``check`` names the check
    that found it (``reach pre-check (grasp)``), else the IK of the step's goal."""
    stage = "ik_collision" if answer.reachable else "ik"
    status = MotionStatus.NO_IK if stage == "ik" else MotionStatus.GOAL_IN_COLLISION
    blockers = ctx.motion.movable_blockers(answer, lambda n: movable(ctx, n), ignore=(item,))
    if blockers and checker is not None:
        run.arm_room += blocked_room(answer, checker, ctx.motion.names, lambda n: movable(ctx, n), ignore=(item,))
    check = check or f"IK of the {step.goal}"
    run.motion(step.name, NoMotion(status), yaw_deg=math.degrees(yaw), blockers=list(blockers), check=check)
    return fl.TryRecord(yaw, stage, step.name, status.name, blockers,
                        ctx.motion.reach_to(goals[step.goal].position), ctx.max_reach, check=check)
