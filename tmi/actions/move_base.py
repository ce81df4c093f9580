"""MoveBase (paper IV.C.1): global navigation to a staging pose in front of the target,
then the local mode's straight approach; after failed picks of an item its base pose is
shifted (sideways, back), so that the arm reaches it in another posture.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from core.status import ExecutionStatus
from core.geometry import Pose, wrap_angle
from planners.actions import Cause, Outcome
from motion import BasePlanner, Footprint

from tmi import poses as ps
from tmi import make_safe as rc
from tmi.actions import steps as st
from tmi.actions.base import ActionHandler
from tmi.context import ActionRun, TmiContext, TmiMemory
from tmi.library import ActionSpec

__all__ = ["MoveBase", "base_goal", "no_base_pose_why", "base_local", "follow_base", "out_then_plan", "carried_radius"]


class MoveBase(ActionHandler):
    """Drive to ``to`` (an item's reach pose or a furniture's front)."""

    required = ("to",)

    def _perform(self, spec: ActionSpec, args: dict, run: ActionRun) -> Outcome:
        ctx, memory, target = self.ctx, self.memory, args["to"]
        began = time.perf_counter()
        goal = base_goal(ctx, memory, target)
        if goal is None:
            return run.failed(Cause.BASE_BLOCKED, no_base_pose_why(ctx, target))
        for step in spec.steps:
            if step.primitive == "base_plan":
                failure = _base_global(ctx, memory, goal, run, phase=step.name)
            elif step.primitive == "base_approach":
                failure = base_local(ctx, memory, goal, run, phase=step.name)
            else:
                raise ValueError(f"MoveBase step {step.name}: primitive {step.primitive} is not a base primitive")
            if failure is not None:
                return failure
        st.tell_base(ctx)
        run.tries = 1
        held = memory.held
        if held is not None and not st.holds(ctx, held.item, min(held.size[:2])):
            return rc.grasp_lost(ctx, memory, held.item, run, f"after moving to {target}", action="MoveBase")
        return run.ok(f"base at {target} ({time.perf_counter() - began:.2f} s)")


def base_goal(ctx: TmiContext, memory: TmiMemory, target: str) -> Pose | None:
    """Where to stand for ``target``: an item's reach pose or a furniture's front; after
    failed picks of the item, shifted sideways or back (another arm posture)."""
    variations = ctx.params.base_variations_m
    lateral, back = variations[memory.pick_failures.get(target, 0) % len(variations)]
    try:
        return ps.base_pose_for_target(ctx.kb.kb, target, ctx.base_model, lateral=lateral, back=back)
    except ValueError:  # no support known for it, or an id the KB does not know
        return None


def no_base_pose_why(ctx: TmiContext, target: str) -> str:
    """Why ``base_goal`` found no pose for ``target``: an item seen last over no furniture
    (fallen off it, onto the floor: seen in fulfillment seeds 1125 and 1382) has nothing to
    stand in front of, which the give-up reason should say rather than only "the base
    cannot reach" it."""
    pose = ctx.kb.pose(target)
    if pose is None:
        return f"MoveBase: no base pose known for target {target!r} (no pose or furniture known for it)"
    x, y, z = (float(v) for v in pose.position)
    return (f"MoveBase: no base pose for target {target!r}: last seen at ({x:.2f}, {y:.2f}, {z:.2f}), "
            f"over no furniture (fallen off it)")


def carried_radius(ctx: TmiContext, memory: TmiMemory) -> float:
    """The disc the base sweeps: its own, or, while the arm holds an item out in a carry
    pose (the folded arm could not take it), out to the hand and the item's far side, with
    ``carry_sweep_margin_m`` to spare (the arm sways as the base turns). The base turning
    near a shelf swung a carried box into it (the disc alone was planned)."""
    radius = float(ctx.robot.radius)
    held = memory.held
    if held is None or st.at_ready(ctx, st.arm_q(ctx)):  # folded, the item rides within the disc
        return radius
    base = np.asarray(ctx.robot.base_pose().position[:2], float)
    world_from_ee = ctx.robot.ee_pose()
    item = world_from_ee.compose(held.ee_from_item)
    hand = float(np.linalg.norm(np.asarray(world_from_ee.position[:2]) - base)) + ctx.params.hand_half_width_m
    carried = float(np.linalg.norm(np.asarray(item.position[:2]) - base)) + 0.5 * math.hypot(*held.size[:2])
    return max(radius, max(hand, carried) + ctx.params.carry_sweep_margin_m)


def base_planner(ctx: TmiContext, run: ActionRun, radius: float | None = None) -> BasePlanner:
    """The SE2 planner over the furniture footprints the KB knows (a disc robot of
    ``radius``, by default the robot's)."""
    footprints, lo, hi = [], np.array([-5.0, -5.0]), np.array([5.0, 5.0])
    margin = ctx.params.floor_margin_m
    for furniture_id in ctx.kb.individuals("Furniture"):
        f = ps.furniture_of(ctx.kb.kb, furniture_id)
        footprints.append(Footprint(f.pose.position[0], f.pose.position[1], f.pose.yaw, f.size[0], f.size[1],
                                    body=ctx.scene.body_of(furniture_id)))
        corner = np.asarray(f.pose.position[:2])
        lo, hi = np.minimum(lo, corner - margin), np.maximum(hi, corner + margin)
    base = np.asarray(ctx.robot.base_pose().position[:2])
    lo, hi = np.minimum(lo, base - 1.0), np.maximum(hi, base + 1.0)
    radius = float(ctx.robot.radius) if radius is None else float(radius)
    return BasePlanner(footprints, radius, (lo[0], hi[0], lo[1], hi[1]), seed=run.query_seed(),
                       max_checks=run.query_checks(ctx.params.base_max_checks_per_query))


def _staging(ctx: TmiContext, planner: BasePlanner, goal: Pose) -> np.ndarray:
    """The global-mode goal: in front of the final pose, far enough for the disc model."""
    yaw = goal.yaw
    backward = -np.array([math.cos(yaw), math.sin(yaw)])
    xy = np.asarray(goal.position[:2])
    for k in range(ctx.params.staging_steps):
        candidate = xy + backward * ctx.params.staging_step_m * k
        if planner.is_valid(candidate[0], candidate[1]):
            return np.array([candidate[0], candidate[1], yaw])
    return np.array([xy[0], xy[1], yaw])


def _xyyaw(pose: Pose) -> np.ndarray:
    return np.array([pose.position[0], pose.position[1], pose.yaw])


def _at(ctx: TmiContext, start: np.ndarray, goal: np.ndarray, tolerance_m: float) -> bool:
    return bool(np.linalg.norm(start[:2] - goal[:2]) < tolerance_m
                and abs(wrap_angle(start[2] - goal[2])) < ctx.params.base_goal_tolerance_rad)


def _base_global(ctx: TmiContext, memory: TmiMemory, goal: Pose, run: ActionRun, *, phase: str) -> Outcome | None:
    began = time.perf_counter()
    planner = base_planner(ctx, run, carried_radius(ctx, memory))
    start = _xyyaw(ctx.robot.base_pose())
    staging = _staging(ctx, planner, goal)
    if _at(ctx, start, staging, 0.02):
        run.add("motion", time.perf_counter() - began)
        return None
    if not planner.is_valid(start[0], start[1]):
        # already close to furniture (the local mode or a viewpoint brought it there)
        result = out_then_plan(planner, start, staging, ctx.params)
    else:
        result = planner.plan(start, staging)
    run.add("motion", time.perf_counter() - began)
    run.motion(phase, result)
    if not result.solved:
        names = ctx.motion.names(b for b in result.colliding_at_goal if b is not None)
        return run.failed(Cause.BASE_BLOCKED, f"MoveBase: no base path to {staging.round(2).tolist()} "
                                              f"({result.status.name})", names)
    return follow_base(ctx, memory, result.path, run, phase=phase)


def out_then_plan(planner: BasePlanner, start: np.ndarray, staging: np.ndarray, params):
    """From a start too close to furniture for the disc model: straight out to the nearest
    free pose, never nearer the furniture than at the start (away from the nearest
    footprint, backwards, or toward the staging pose, in ``staging_step_m`` steps), then
    the global plan from there, as one path. A straight line all the way to a far staging
    pose (what it was) crosses the furniture between them (seen: after a look from a
    viewpoint beside a rack, every move ran into it). No such pose within
    ``staging_steps`` steps: the straight line to the staging pose, as before."""
    def clearance(xy) -> float:
        return min((f.distance(xy[0], xy[1]) for f in planner.footprints), default=math.inf)

    here = clearance(start[:2])
    eps = 0.01
    away = np.array([clearance(start[:2] + [eps, 0.0]) - clearance(start[:2] - [eps, 0.0]),
                     clearance(start[:2] + [0.0, eps]) - clearance(start[:2] - [0.0, eps])])
    towards = staging[:2] - start[:2]
    directions = [d / float(np.linalg.norm(d)) for d in (away, -np.array([math.cos(start[2]), math.sin(start[2])]),
                                                          towards) if float(np.linalg.norm(d)) > 1e-9]
    for k in range(1, params.staging_steps + 1):
        for direction in directions:
            xy = start[:2] + direction * params.staging_step_m * k
            if not planner.is_valid(xy[0], xy[1]):
                continue
            out = planner.approach_path(start, np.array([xy[0], xy[1], start[2]]), radius=max(here - 1e-6, 0.0))
            if not out.solved:
                continue
            rest = planner.plan(out.path[-1], staging)
            return replace(rest, path=list(out.path) + list(rest.path[1:]) if rest.solved else [],
                           validity_checks=out.validity_checks + rest.validity_checks,
                           planning_time_s=out.planning_time_s + rest.planning_time_s)
    return planner.approach_path(start, staging)


def base_local(ctx: TmiContext, memory: TmiMemory, goal: Pose, run: ActionRun, *,
               phase: str = "local_approach") -> Outcome | None:
    """Local mode: a straight line to the goal; once more if the base stopped short
    (base slip, as on the carpet of the paper's demonstration)."""
    planner = base_planner(ctx, run)
    for _ in range(ctx.params.local_approach_attempts):
        began = time.perf_counter()
        start = _xyyaw(ctx.robot.base_pose())
        if _at(ctx, start, _xyyaw(goal), ctx.params.base_goal_tolerance_m):
            return None
        result = planner.approach_path(start, _xyyaw(goal), radius=0.0)
        run.add("motion", time.perf_counter() - began)
        run.motion(phase, result)
        if not result.solved:
            return run.failed(Cause.BASE_BLOCKED, f"MoveBase: the final approach is blocked ({result.status.name})")
        failure = follow_base(ctx, memory, result.path, run, phase=phase)
        if failure is not None:
            return failure
    return None


def follow_base(ctx: TmiContext, memory: TmiMemory, path, run: ActionRun, *, phase: str) -> Outcome | None:
    """Fold the arm, then drive the path; a stop on contact is BASE_BLOCKED by what it hit."""
    rc.ensure_ready(ctx, memory, run)
    began = time.perf_counter()
    result = ctx.base_executor.follow_base_path(path, phase=phase)
    run.add("execution", time.perf_counter() - began)
    if result is None:
        return run.failed(Cause.BASE_BLOCKED, f"MoveBase: the base executor returned no result ({phase})")
    if result.status in (ExecutionStatus.SUCCEEDED, ExecutionStatus.STOPPED_SHORT):
        return None  # a short stop is corrected by the local approach (or left to perception)
    status, contacts = result.status.name, tuple(result.contacts)
    run.executed(f"execute_{phase}", result, contacts=list(contacts))
    st.tell_base(ctx)
    return run.failed(Cause.BASE_BLOCKED, f"MoveBase: the base stopped ({status}) on {', '.join(contacts) or '?'}",
                      tuple(c for c in contacts if st.movable(ctx, c)))
