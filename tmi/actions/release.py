"""ReleaseObject / ReleaseAside (paper IV.C.4): put the held item down in an empty slot
(or drop it into a basket), mirroring the pick: the yaw loop over up to
``release_slots`` slots (where the open hand fits first; the slots of this item's failed
releases there last), every motion planned first, then execution and a look that checks
the item rests where it was set (within ``release_tolerance_m``).

The hand lowers the item until its bottom is ``release_drop_m`` above the surface and
opens; then the open hand leaves without touching it: on an open top it rises until the
fingers are ``release_clear_m`` above the item's top (from the item's height, where it
was held and the fingers' length), then backs out level along the approach; under a
board it backs out along the approach line until the fingertips are clear of the item's
near side. After the hand opened, that way out is planned again around the item where it
really stands.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np

from core.geometry import Pose
from planners.actions import Cause, Outcome

from tmi import failures as fl
from tmi import poses as ps
from tmi import make_safe as rc
from tmi.actions import steps as st
from tmi.actions.base import ActionHandler
from tmi.actions.let_go import free_hand, retreat_watched
from tmi.actions.looking import look
from tmi.actions.slots import item_goal, release_points
from tmi.context import ActionRun, HeldState, TmiContext
from tmi.library import ActionSpec
from tmi.lying import held_model

__all__ = ["ReleaseObject", "prerelease_distance", "retreat_goals", "rise_to_clear"]


class ReleaseObject(ActionHandler):
    """Release the held ``item`` on (or into) ``place``."""

    required = ("item", "place")

    def _perform(self, spec: ActionSpec, args: dict, run: ActionRun) -> Outcome:
        ctx, memory = self.ctx, self.memory
        item, place = args["item"], args["place"]
        refused = rc.check_held(ctx, memory, item, run, "ReleaseObject", "before releasing it")
        if refused is not None:
            return refused
        held = memory.held
        furniture = ps.furniture_of(ctx.kb.kb, place)
        container = st.is_container(ctx, place)
        beneficiary = args.get("beneficiary", "")
        slots = release_points(ctx, held, furniture, container=container, keep_clear=beneficiary,
                               failed=memory.release_failures.get((item, place), ()),
                               arm_room=memory.arm_room.get(beneficiary, ()) if beneficiary else ())
        if not slots:
            return run.failed(Cause.RELEASE_FAILED, f"ReleaseObject: no empty slot for {item} on {place}")
        shoulder = ctx.motion.shoulder()
        world_from_ee = ctx.robot.ee_pose()
        tries: list[fl.TryRecord] = []
        max_tries = ctx.params.max_yaw_tries if spec.yaw_variation else 1
        tried = []
        for slot in slots[:ctx.params.release_slots]:
            heading = math.atan2(slot[1] - shoulder[1], slot[0] - shoulder[0])
            tried.append(slot)
            for yaw in fl.yaw_schedule(heading, step=ctx.params.yaw_step_rad, max_tries=max_tries):
                if run.tries and run.exhausted():
                    break
                run.tries += 1
                attempt = self._plan_try(spec, item, place, furniture, container, slot, yaw, world_from_ee, run)
                tries.append(attempt.record)
                if attempt.record.stage == "ok":
                    outcome = self._execute(spec, item, place, container, attempt, run,
                                            aside_for=args.get("beneficiary", ""))
                    self._remember(item, place, tried, outcome.success)
                    return outcome
        self._remember(item, place, tried, False)
        diagnosis = fl.classify_motion_failures(item, tries, timed_out=run.exhausted())
        return run.failed(diagnosis.cause, f"ReleaseObject: {diagnosis.message}", diagnosis.objects)

    def _remember(self, item: str, place: str, slots, success: bool) -> None:
        """The slots of a failed release of ``item`` on ``place`` go last the next time (the
        way home after a give-up, a retry after a replan); a release that worked forgets them."""
        key = (item, place)
        if success:
            self.memory.release_failures.pop(key, None)
            return
        self.memory.release_failures.setdefault(key, []).extend(np.asarray(s, float).copy() for s in slots)

    # ------------------------------------------------------------ planning
    def _plan_try(self, spec, item, place, furniture, container, slot, yaw, world_from_ee: Pose, run) -> st.Try:
        """The item at the slot with the hand approaching along ``yaw``; mirrors the pick."""
        ctx, held = self.ctx, self.memory.held
        attempt = st.Try(yaw=yaw)
        goal = item_goal(ctx, held, slot, yaw, world_from_ee)
        release = goal.compose(held.ee_from_item.inverse())
        gad = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        back = prerelease_distance(ctx, held, None if container else furniture, goal, gad)
        position = np.asarray(release.position)
        prerelease = position - back * gad + ctx.params.release_above_m * st.WORLD_Z
        retreat, back_out = retreat_goals(ctx, held, None if container else furniture, goal, release, gad,
                                          prerelease)
        goals = {"prerelease": Pose(tuple(prerelease), release.orientation), "release": release, "retreat": retreat}
        attached = held_model(ctx.motion, item, release, goal, held.size, held.shape)
        attempt.record = st.plan_steps(ctx, self.memory, spec, attempt, goals, item=item, support=place,
                                       held=attached, run=run)
        attempt.goals["item_goal"] = goal
        if back_out is not None and attempt.record.stage == "ok":
            attempt.goals["retreat_back"] = back_out
            self._plan_back_out(item, attempt, back_out, run)
        return attempt

    def _plan_back_out(self, item: str, attempt: st.Try, back_out: Pose, run: ActionRun) -> None:
        """The level back-out after the rise, appended to the planned retreat (none found:
        the fold starts from the top of the rise, where the fingers are clear already)."""
        ctx = self.ctx
        rise = attempt.plans.get("retreat")
        if rise is None or not rise.solved:
            return
        checker = ctx.motion.checker(exclude=[item, *self.memory.held_ids()])
        more = ctx.motion.cartesian(rise.path[-1], back_out, checker)
        run.charge(more.validity_checks)
        if more.solved:
            attempt.plans["retreat"] = replace(rise, path=list(rise.path) + list(more.path[1:]),
                                               validity_checks=rise.validity_checks + more.validity_checks)

    # ------------------------------------------------------------ execution
    def _execute(self, spec, item, place, container: bool, attempt: st.Try, run: ActionRun, *,
                 aside_for: str = "") -> Outcome:
        ctx, memory = self.ctx, self.memory
        intended = attempt.goals["item_goal"]
        opened = False
        for step in spec.steps:
            if step.primitive == "arm_plan" and opened and step.goal == "ready":
                # the item now stands in the slot: fold from where the hand really is (an
                # open hand still against the item backs out first, never drags it along)
                rc.ensure_ready(ctx, memory, run)
                continue
            if step.primitive == "arm_plan":
                allowed = (item, place) if step.near else ()
                path = attempt.plans[step.name].path
                if opened:  # the item now stands in the slot: plan around where it really is, and
                    # a touch of it stops the way out (``retreat_watched``)
                    result = retreat_watched(ctx, memory, item, place, run, phase=step.name, fallback=path,
                                             plan_path=lambda: self._replan_after_release(step, item, attempt, run))
                else:
                    result = st.follow(ctx, memory, path, run, allowed=allowed, phase=step.name)
                failure = rc.execution_failure(ctx, memory, step.name, item, result, run, support=place,
                                               retrace_path=not opened)
                if failure is not None and not opened:
                    if memory.held is not None and st.holds(ctx, item, min(memory.held.size[:2])):
                        # still carrying it: to the carry pose, clear of what it touched, so
                        # that the base can move and the release be tried again
                        rc.carry_home(ctx, memory, run, allowed=tuple(result.contacts) + (place,))
                    return failure
                if failure is not None:
                    # the item is already down; the empty hand stopped on its way out (it
                    # backed off and folded as best it could): whether the release worked
                    # is for perception to say, the stop itself does not undo it
                    return self._check(item, place, container, intended, run, aside_for=aside_for)
            elif step.primitive == "gripper_open":
                st.gripper(ctx, run, opening=True)
                memory.held = None
                opened = True
                now = ctx.clock()
                # believed where it was let go (on a surface) until the check perceives it
                ctx.kb.released(item, ctx.robot.hand_id, now, pose=None if container else intended)
                ctx.kb.set_hand(False, ctx.robot.gripper_opening(), now)
                free_hand(ctx, memory, item, place, run)     # still touching it: off it first
            elif step.primitive == "check_release":
                return self._check(item, place, container, intended, run, aside_for=aside_for)
        return run.ok(f"released {item} on {place}")

    def _replan_after_release(self, step, item: str, attempt: st.Try, run: ActionRun):
        """Re-plan a step after the hand let go: the pre-planned path was checked while
        the item was still in the hand, so it does not avoid the item in its slot."""
        ctx = self.ctx
        began = time.perf_counter()
        q = st.arm_q(ctx)
        if step.near:
            result = self._way_out(item, attempt, step, q, run)
        else:  # a step to a planned configuration (the library's steps after the release)
            checker = ctx.motion.checker()
            result = ctx.motion.plan(q, attempt.plans[step.name].path[-1], checker, max_checks=run.query_checks(),
                                     seed=run.query_seed())
        run.add("motion", time.perf_counter() - began)
        run.motion(f"{step.name}_replanned", result)
        return result.path if result.solved else None

    def _way_out(self, item: str, attempt: st.Try, step, q, run: ActionRun):
        """The open hand's straight way out (the rise, then the level back-out), checked
        against the released item where it stands: the fingers must clear it. When the
        hand is too close to it for the check (an open finger a hair from its side), the
        same lines without it."""
        ctx = self.ctx
        waypoints = [attempt.goals[step.goal]] + ([attempt.goals["retreat_back"]] if "retreat_back" in attempt.goals
                                                  and step.goal == "retreat" else [])
        result = None
        for exclude in ([], [item]):
            if result is not None:
                run.charge(result.validity_checks)   # the refused way was work too
            result = _lines(ctx, q, waypoints, ctx.motion.checker(exclude=exclude))
            if result.solved:
                break
        return result

    def _check(self, item, place, container: bool, intended: Pose, run: ActionRun, *, aside_for: str = "") -> Outcome:
        """Perceive the slot again: the item must rest where it was released (dropped
        into a basket: anywhere inside it, as the KB's ``inside/2`` says). Set aside for
        ``aside_for`` (a relocation), it must stand upright on ``place`` out of that item's
        way, wherever on it: the slot was only a means (a grasp that pushed the item in the
        hand sets it down a few centimetres off the slot, which is no failure of a set-aside)."""
        ctx = self.ctx
        if container:
            furniture = ps.furniture_of(ctx.kb.kb, place)
            floor = furniture.levels[0] if furniture.levels else 0.0
            seen = look(ctx, (intended.position[0], intended.position[1], floor), run)
            if item in seen and ctx.kb.ask("inside", item, place):
                return run.ok(f"dropped {item} into {place}")
            return self._not_there(item, seen, run, f"dropped over {place}, not inside it:")
        expected = np.asarray(intended.position) - np.array([0.0, 0.0, ctx.params.release_drop_m])
        seen = look(ctx, expected, run)
        observed = ctx.kb.pose(item) if item in seen else None
        if observed is not None and fl.release_ok(expected, observed.position,
                                                  tolerance_xy=ctx.params.release_tolerance_m):
            return run.ok(f"released {item} on {place}")
        if observed is not None and aside_for and self._out_of_the_way(item, place, aside_for, expected, observed):
            off = float(np.linalg.norm(np.asarray(observed.position[:2]) - expected[:2]))
            return run.ok(f"set {item} aside on {place}, {off:.3f} m from the slot and out of {aside_for}'s way")
        return self._not_there(item, seen, run, f"expected at {np.round(expected, 3).tolist()} on {place},")

    def _out_of_the_way(self, item: str, place: str, beneficiary: str, expected, observed: Pose) -> bool:
        """Whether the item set aside was seen standing upright on ``place`` (at the slot's
        height) where it neither occludes nor may hide ``beneficiary`` (the KB's rules)."""
        kb = self.ctx.kb
        upright = abs(float(observed.position[2]) - float(expected[2])) <= fl.RELEASE_TOLERANCE_Z_M
        return (upright and bool(kb.ask("on_physical", item, place)) and not kb.ask("occludes", item, beneficiary)
                and not kb.ask("may_hide", item, beneficiary))

    def _not_there(self, item: str, seen: set[str], run: ActionRun, expectation: str) -> Outcome:
        """RELEASE_FAILED: where the item was seen instead; not seen, the KB forgets its pose."""
        observed = self.ctx.kb.pose(item) if item in seen else None
        if observed is None:
            self.ctx.kb.forget_pose(item, self.ctx.clock())
        where = "not seen" if observed is None else f"seen at {np.round(observed.position, 3).tolist()}"
        return run.failed(Cause.RELEASE_FAILED, f"ReleaseObject: {item} {expectation} {where}", (item,))


def _lines(ctx: TmiContext, q, waypoints, checker):
    """Straight hand lines through ``waypoints`` from ``q``, as one motion result. The
    first line must be found (its failure is the answer); a later one that is not found
    leaves the lines before it (the fold then starts where they end)."""
    result = None
    for waypoint in waypoints:
        start = q if result is None else result.path[-1]
        segment = ctx.motion.cartesian(start, waypoint, checker)
        if not segment.solved:
            return segment if result is None else result
        result = segment if result is None else replace(
            result, path=list(result.path) + list(segment.path[1:]),
            validity_checks=result.validity_checks + segment.validity_checks)
    return result


def rise_to_clear(ctx: TmiContext, held: HeldState, goal: Pose, release: Pose) -> float:
    """How far the open hand at ``release`` rises for its fingers to be ``release_clear_m``
    above the top of the item let go there (it drops ``release_drop_m`` first): from the
    item's height and the fingers' reach back from the tips to the palm."""
    matrix = release.matrix()
    tips_z = float(matrix[2, 3])
    palm_z = tips_z - ctx.gripper.finger_depth * float(matrix[2, 2])
    lowest = min(tips_z, palm_z) - ctx.params.finger_half_width_m
    item_top = float(goal.position[2]) + 0.5 * held.size[2] - ctx.params.release_drop_m
    return max(0.0, item_top + ctx.params.release_clear_m - lowest)


def retreat_goals(ctx: TmiContext, held: HeldState, furniture: ps.Furniture | None, goal: Pose, release: Pose,
                  gad: np.ndarray, prerelease) -> tuple[Pose, Pose | None]:
    """(retreat, back-out): where the open hand goes after letting the item go at
    ``release`` (the item at ``goal``, the level approach ``gad``), without touching it.

    - ``furniture`` None (a basket): straight up, clear of the item and at least ``retreat_m``.
    - under a board: back along the approach line toward the prerelease (a palm on the
      item's top edge, backed out level, dragged a carton out of its slot) until the
      fingertips are clear of the item's near side, at least ``retreat_m``.
    - an open top (a counter): up until the fingers clear the item's top, then back
      ``retreat_m`` level along the approach (backed out level at once, the fingers
      dragged an item off a counter's front edge)."""
    params = ctx.params
    position = np.asarray(release.position, float)
    rise = rise_to_clear(ctx, held, goal, release)
    if furniture is None:
        return Pose(tuple(position + max(params.retreat_m, rise) * st.WORLD_Z), release.orientation), None
    if st.board_above(furniture, float(goal.position[2]) - 0.5 * held.size[2]):
        direction = np.asarray(prerelease, float) - position
        direction /= np.linalg.norm(direction)
        level = max(float(-direction[:2] @ gad[:2]), 0.1)      # the level part of each metre back
        # the item's half extent along the approach, from its axes (a box turned in its slot)
        half = 0.5 * float(np.abs(goal.matrix()[:3, :3].T @ gad) @ np.asarray(held.size, float))
        tips_in = float((position - np.asarray(goal.position))[:2] @ gad[:2]) + half
        distance = max(params.retreat_m, (tips_in + params.release_clear_m) / level)
        return Pose(tuple(position + distance * direction), release.orientation), None
    up = position + rise * st.WORLD_Z
    return (Pose(tuple(up), release.orientation),
            Pose(tuple(up - params.retreat_m * gad), release.orientation))


def prerelease_distance(ctx: TmiContext, held: HeldState, furniture: ps.Furniture | None, item_goal: Pose,
                        gad: np.ndarray) -> float:
    """How far the prerelease backs off from the release along the approach: the whole
    carried item outside the furniture's front (a large box half inside the shelf at
    the end of the free-space motion grazes the boards), at least ``prerelease_min_m``.
    ``furniture`` None: a basket or an unknown place (nothing to clear)."""
    params = ctx.params
    if furniture is None:
        return params.prerelease_min_m
    slot_floor = float(item_goal.position[2]) - 0.5 * held.size[2]
    if not st.board_above(furniture, slot_floor):  # an open top (a counter): nothing to graze above
        return params.prerelease_min_m
    into = -float(gad[:2] @ ps.front_normal(furniture))
    if into < 0.3:
        return params.prerelease_min_m
    depth = furniture.front_x - float(ps.local_xy(furniture, item_goal.position)[0])
    # the item's extent along the approach (its footprint's half diagonal bounds it)
    half = 0.5 * math.hypot(*held.size[:2])
    return float(np.clip((depth + half) / into + params.pregrasp_outside_m, params.prerelease_min_m,
                         params.prerelease_max_m))
