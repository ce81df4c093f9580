"""Every way the TMI makes the arm and the hand safe again after a failure.

- ``ensure_ready``: fold the arm before the base moves; an empty hand resting against
  something (START_IN_COLLISION), or too deep in a shelf for the planner to find the way
  out within its budget, backs out along its approach axis first.
- ``execution_failure``: a stopped execution -> its cause (DROPPED -> GRASP_LOST, a
  contact -> BLOCKED_BY the movable bodies hit, else MOTION_FAILED), after retracing the
  part of the path already run and folding the arm.
- ``free_and_carry``: stopped while carrying the item out: to the carry pose, else a
  straight ``escape`` to the postgrasp first, brushing what it touches.
- ``let_go``: stuck holding the item over its shelf: open, back out, fold.
- ``grasp_lost``: the hand holds nothing although it should: open, tell the KB, back out.

Each recovery motion is recorded in the action's motions under its kind (``retrace``,
``back_out``, ``escape``, ``carry_home``, ``return_ready``) and executed with that kind
as its ``phase``.
"""

from __future__ import annotations

import numpy as np

from core.status import ExecutionStatus
from core.geometry import Pose
from planners.actions import Cause, Outcome
from motion import MotionStatus

from tmi import poses as ps
from tmi.actions import steps as st
from tmi.context import ActionRun, TmiContext, TmiMemory

__all__ = [
    "ensure_ready", "back_out", "retrace", "carry_home", "free_and_carry", "let_go", "grasp_lost",
    "tell_not_held", "execution_failure", "over", "run_motion",
]


def run_motion(ctx: TmiContext, memory: TmiMemory, kind: str, result, run: ActionRun, *, allowed=()) -> bool:
    """Record a planned motion and, if it was found, execute it; whether it ran through."""
    run.motion(kind, result)
    return result.solved and st.succeeded(st.follow(ctx, memory, result.path, run, allowed=allowed, phase=kind))


def ensure_ready(ctx: TmiContext, memory: TmiMemory, run: ActionRun) -> None:
    """Fold the arm before the base moves (the long motion happens in free space).
    Holding something, the pick already left the arm where it carries the item."""
    if memory.held is not None:
        return
    q = np.asarray(ctx.robot.arm_configuration(), float)
    if st.at_ready(ctx, q):
        return
    ready = np.asarray(ctx.robot.ready_configuration, float)
    checker = ctx.motion.checker(exclude=memory.held_ids(), held=st.held_object_model(ctx, memory))
    result = ctx.motion.plan(q, ready, checker, max_checks=run.query_checks(), seed=run.query_seed())
    run.motion("return_ready", result)
    if not result.solved and result.status is not MotionStatus.GOAL_IN_COLLISION:
        # the empty hand rests against something (a neighbour of a released item, a
        # board), or is too deep in the furniture for the planner to find the way out:
        # back it out along its approach axis first, brushing what it touches
        touching: tuple[str, ...] = ()
        if result.status is MotionStatus.START_IN_COLLISION:
            with checker.preserved_state():
                checker.refresh()
                touching = ctx.motion.names(checker.colliding_bodies(q))
        stuck = bool(touching) or result.status is not MotionStatus.START_IN_COLLISION
        if stuck and back_out(ctx, memory, touching, run):
            result = ctx.motion.plan(st.arm_q(ctx), ready, ctx.motion.checker(), max_checks=run.query_checks(),
                                     seed=run.query_seed())
            run.motion("return_ready", result)
    if result.solved:
        st.follow(ctx, memory, result.path, run, phase="return_ready")


def back_out(ctx: TmiContext, memory: TmiMemory, touching: str | tuple[str, ...], run: ActionRun) -> bool:
    """After a slip the open hand may still be around the item in the shelf (or rest
    against the bodies named in ``touching``): a straight line back along the approach
    axis (and a little up), brushing them, before folding the arm. Whether it backed out."""
    touching = (touching,) if isinstance(touching, str) else tuple(touching)
    q = st.arm_q(ctx)
    if st.at_ready(ctx, q):
        return False
    ee = ctx.robot.ee_pose()
    approach = ee.matrix()[:3, 2].copy()
    approach[2] = 0.0
    norm = float(np.linalg.norm(approach))
    if norm < 1e-6:
        return False
    back = -approach / norm
    checker = ctx.motion.checker(exclude=list(touching))
    for distance, up in ctx.params.back_out_m:
        goal = Pose(tuple(np.asarray(ee.position) + distance * back + up * st.WORLD_Z), ee.orientation)
        result = ctx.motion.cartesian(q, goal, checker)
        run.motion("back_out", result)
        if result.solved:
            st.follow(ctx, memory, result.path[1:] or result.path, run, allowed=touching, phase="back_out")
            return True
    return False


def retrace(ctx: TmiContext, memory: TmiMemory, result, run: ActionRun, also_allowed=()) -> None:
    """After a safety stop, back along the part of the path already run (it was free
    when planned) so that the arm, and what it carries, no longer touches anything."""
    back = (result.details or {}).get("retrace")
    if not back:
        return
    allowed = tuple(result.contacts) + tuple(also_allowed)
    outcome = st.follow(ctx, memory, back, run, allowed=allowed, phase="retrace")
    run.executed("retrace", outcome)


def carry_home(ctx: TmiContext, memory: TmiMemory, run: ActionRun, allowed=()) -> bool:
    """Holding the item after a safety stop (retraced off the contact): plan again, with
    the held object's margin, to where the hand carries it. Whether that worked."""
    q = st.arm_q(ctx)
    held = st.held_object_model(ctx, memory)
    if held is None:
        return False
    checker = ctx.motion.held_checker(q, exclude=memory.held_ids(), held=held, margin=ctx.params.held_margin_m)
    goal = st.carry_configuration(ctx, checker, q, np.asarray(ctx.robot.ready_configuration, float), run)
    result = ctx.motion.plan(q, goal, checker, max_checks=run.query_checks(), seed=run.query_seed())
    # ``allowed``: what the item touched where it stopped (the plan leaves it at once)
    return run_motion(ctx, memory, "carry_home", result, run, allowed=allowed)


def free_and_carry(ctx: TmiContext, memory: TmiMemory, support: str, postgrasp: Pose | None, touching,
                   run: ActionRun) -> bool:
    """Holding the item after a safety stop on the way out: to the carry pose, and if
    the arm cannot plan from where it stopped (the item still touches the neighbour or
    the board), first a straight line of the hand out to the postgrasp pose, brushing
    what it touches. Whether the item is now carried clear of the furniture."""
    if carry_home(ctx, memory, run, allowed=tuple(touching)):
        return True
    if postgrasp is None:
        return False
    brushed = tuple(dict.fromkeys([*touching, *([support] if support else [])]))
    checker = ctx.motion.checker(exclude=[*brushed, *memory.held_ids()], held=st.held_object_model(ctx, memory))
    if not run_motion(ctx, memory, "escape", ctx.motion.cartesian(st.arm_q(ctx), postgrasp, checker), run,
                      allowed=brushed):
        return False
    return carry_home(ctx, memory, run, allowed=brushed)


def over(ctx: TmiContext, furniture_id: str) -> bool:
    """Whether the hand is over ``furniture_id``'s footprint (letting go there sets the
    item down on it rather than dropping it on the floor)."""
    furniture = st.furniture(ctx, furniture_id)
    if furniture is None:
        return False
    local = ps.local_xy(furniture, ctx.robot.ee_pose().position)
    return abs(local[0]) < 0.5 * furniture.size[0] and abs(local[1]) < 0.5 * furniture.size[1]


def let_go(ctx: TmiContext, memory: TmiMemory, item: str, failure: Outcome, run: ActionRun) -> Outcome:
    """Stuck holding ``item`` in the furniture it came from: open the hand there (the
    item stays on its support), back the empty hand out and fold the arm, so the
    robot can move again; the item's pose is unknown until perceived again."""
    memory.held = None
    st.gripper(ctx, run, opening=True)
    tell_not_held(ctx, item)
    back_out(ctx, memory, item, run)
    ensure_ready(ctx, memory, run)
    return run.failed(Cause.MOTION_FAILED, f"{failure.message}; no way out holding {item}: let go of it "
                                           f"and backed out", failure.objects)


def check_held(ctx: TmiContext, memory: TmiMemory, item: str, run: ActionRun, action: str,
               when: str) -> Outcome | None:
    """None when the hand holds ``item`` as the TMI remembers; else the GRASP_LOST outcome of
    an action (``ReleaseObject``, ``PlaceOn``, ...) that needs it held, the KB corrected."""
    held = memory.held
    if held is None or held.item != item:
        if st.in_hand(ctx) != item:  # the KB may still believe it held: it is not
            tell_not_held(ctx, item)
        return run.failed(Cause.GRASP_LOST, f"{action}: expected to hold {item}, the hand holds "
                                            f"{held.item if held else 'nothing'}", (item,))
    if not st.holds(ctx, item, min(held.size[:2])):
        return grasp_lost(ctx, memory, item, run, when, action=action)
    return None


def grasp_lost(ctx: TmiContext, memory: TmiMemory, item: str, run: ActionRun, when: str, *,
               action: str = "PickObject") -> Outcome:
    """The hand holds nothing although ``item`` was believed in it: open the hand, tell
    the KB (no longer grasped, pose unknown until perceived again), back the empty
    hand out of the furniture and fold the arm; the cause is GRASP_LOST."""
    opening = float(ctx.robot.gripper_opening())
    memory.held = None
    st.gripper(ctx, run, opening=True)
    tell_not_held(ctx, item)
    back_out(ctx, memory, item, run)
    ensure_ready(ctx, memory, run)
    return run.failed(Cause.GRASP_LOST, f"{action}: {item} is not in the hand {when} (opening {opening:.3f} m)",
                      (item,))


def tell_not_held(ctx: TmiContext, item: str) -> None:
    """Observation: the hand is empty. The KB stops believing ``item`` is grasped (a
    Releasing event without a pose drops its pose belief too), the hand is open."""
    now = ctx.clock()
    if ctx.kb.believed_grasped(item) or ctx.kb.hand_holding() == item:
        ctx.kb.released(item, ctx.robot.hand_id, now)
    else:
        ctx.kb.forget_pose(item, now)
    ctx.kb.set_hand(False, ctx.robot.gripper_opening(), now)


def execution_failure(ctx: TmiContext, memory: TmiMemory, step: str, item: str, result, run: ActionRun, *,
                      support: str = "", retrace_path: bool = True) -> Outcome | None:
    """Turn a failed arm execution into a cause: a drop is GRASP_LOST, a safety stop on
    contact is BLOCKED_BY the bodies hit (perceive again, relocate or retry).

    ``retrace_path`` False: do not back along the path already run (after a release it
    leads the open hand back onto the item just let go); folding backs out instead."""
    if st.succeeded(result):
        return None
    if result is None:
        return run.failed(Cause.MOTION_FAILED, f"{step}: the arm executor returned no result")
    run.executed(f"execute_{step}", result, contacts=list(result.contacts))
    if result.status is ExecutionStatus.DROPPED:
        action = "ReleaseObject" if run.action.name.startswith("Release") else "PickObject"
        return grasp_lost(ctx, memory, memory.held.item if memory.held else item, run, f"during {step}",
                          action=action)
    contacts = tuple(c for c in result.contacts if st.movable(ctx, c) and c != item)
    # carrying the item, backing off may brush the furniture it came from
    if retrace_path:
        retrace(ctx, memory, result, run, also_allowed=(support,) if support and memory.held is not None else ())
    ensure_ready(ctx, memory, run)
    if contacts:
        return run.failed(Cause.BLOCKED_BY, f"{step}: the arm stopped on contact with {', '.join(contacts)}", contacts)
    return run.failed(Cause.MOTION_FAILED, f"{step}: execution failed ({result.status.name}: {result.message})")
