"""ReleaseObject / ReleaseAside (paper IV.C.4): put the held item down in an empty slot
(or drop it into a basket), mirroring the pick: the yaw loop over up to
``release_slots`` slots, every motion planned first, then execution and a look that
checks the item rests where it was let go.
"""

from __future__ import annotations

import math
import time

import numpy as np

from core.geometry import Pose, wrap_angle
from planners.actions import Cause, Outcome

from tmi import failures as fl
from tmi import poses as ps
from tmi import make_safe as rc
from tmi.actions import steps as st
from tmi.actions.base import ActionHandler
from tmi.actions.looking import look
from tmi.actions.slots import release_points
from tmi.context import ActionRun, HeldState, TmiContext
from tmi.library import ActionSpec

__all__ = ["ReleaseObject", "prerelease_distance"]


class ReleaseObject(ActionHandler):
    """Release the held ``item`` on (or into) ``place``."""

    required = ("item", "place")

    def _perform(self, spec: ActionSpec, args: dict, run: ActionRun) -> Outcome:
        ctx, memory = self.ctx, self.memory
        item, place = args["item"], args["place"]
        held = memory.held
        if held is None or held.item != item:
            if st.in_hand(ctx) != item:  # the KB may still believe it held: it is not
                rc.tell_not_held(ctx, item)
            return run.failed(Cause.GRASP_LOST, f"ReleaseObject: expected to hold {item}, the hand holds "
                                                f"{held.item if held else 'nothing'}", (item,))
        if not st.holds(ctx, item, min(held.size[:2])):
            return rc.grasp_lost(ctx, memory, item, run, "before releasing it", action="ReleaseObject")
        furniture = ps.furniture_of(ctx.kb.kb, place)
        container = st.is_container(ctx, place)
        slots = release_points(ctx, held, furniture, container=container, keep_clear=args.get("beneficiary", ""))
        if not slots:
            return run.failed(Cause.RELEASE_FAILED, f"ReleaseObject: no empty slot for {item} on {place}")
        shoulder = ctx.motion.shoulder()
        world_from_ee = ctx.robot.ee_pose()
        tries: list[fl.TryRecord] = []
        max_tries = ctx.params.max_yaw_tries if spec.yaw_variation else 1
        for slot in slots[:ctx.params.release_slots]:
            heading = math.atan2(slot[1] - shoulder[1], slot[0] - shoulder[0])
            for yaw in fl.yaw_schedule(heading, step=ctx.params.yaw_step_rad, max_tries=max_tries):
                if run.tries and run.exhausted():
                    break
                run.tries += 1
                attempt = self._plan_try(spec, item, place, furniture, container, slot, yaw, world_from_ee, run)
                tries.append(attempt.record)
                if attempt.record.stage == "ok":
                    return self._execute(spec, item, place, container, attempt, run)
        diagnosis = fl.classify_motion_failures(item, tries, timed_out=run.exhausted())
        return run.failed(diagnosis.cause, f"ReleaseObject: {diagnosis.message}", diagnosis.objects)

    # ------------------------------------------------------------ planning
    def _plan_try(self, spec, item, place, furniture, container, slot, yaw, world_from_ee: Pose, run) -> st.Try:
        """The item at the slot with the hand approaching along ``yaw``; mirrors the pick."""
        ctx, held = self.ctx, self.memory.held
        attempt = st.Try(yaw=yaw)
        item_goal = _item_goal(ctx, held, slot, yaw, world_from_ee)
        release = item_goal.compose(held.ee_from_item.inverse())
        gad = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        back = prerelease_distance(ctx, held, None if container else furniture, item_goal, gad)
        position = np.asarray(release.position)
        prerelease = position - back * gad + ctx.params.release_above_m * st.WORLD_Z
        # the open hand backs out: under a board the way it came in (back and up toward the
        # prerelease: a palm resting on the item's top edge, backed out level, dragged a
        # carton out of its slot); on an open top level (rising there, the finger pads
        # lifted a can)
        retreat = position - ctx.params.retreat_m * gad
        if not container and st.board_above(furniture, float(item_goal.position[2]) - 0.5 * held.size[2]):
            retreat = position + ctx.params.retreat_m * (prerelease - position) / np.linalg.norm(prerelease - position)
        goals = {
            "prerelease": Pose(tuple(prerelease), release.orientation),
            "release": release,
            "retreat": Pose(tuple(retreat), release.orientation),
        }
        if container:  # dropped: the open hand rises off the falling item first
            goals["retreat"] = Pose(tuple(position + ctx.params.retreat_m * st.WORLD_Z), release.orientation)
        held_model = ctx.motion.held(item, release, item_goal)
        attempt.record = st.plan_steps(ctx, self.memory, spec, attempt, goals, item=item, support=place,
                                       held=held_model, run=run)
        attempt.goals["item_goal"] = item_goal
        return attempt

    # ------------------------------------------------------------ execution
    def _execute(self, spec, item, place, container: bool, attempt: st.Try, run: ActionRun) -> Outcome:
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
                if opened:  # the item now stands in the slot: plan around where it really is
                    path = self._replan_after_release(step, item, attempt, run) or path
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
                    return self._check(item, place, container, intended, run)
            elif step.primitive == "gripper_open":
                st.gripper(ctx, run, opening=True)
                memory.held = None
                opened = True
                now = ctx.clock()
                # believed where it was let go (on a surface) until the check perceives it
                ctx.kb.released(item, ctx.robot.hand_id, now, pose=None if container else intended)
                ctx.kb.set_hand(False, ctx.robot.gripper_opening(), now)
            elif step.primitive == "check_release":
                return self._check(item, place, container, intended, run)
        return run.ok(f"released {item} on {place}")

    def _replan_after_release(self, step, item: str, attempt: st.Try, run: ActionRun):
        """Re-plan a step after the hand let go: the pre-planned path was checked while
        the item was still in the hand, so it does not avoid the item in its slot."""
        ctx = self.ctx
        began = time.perf_counter()
        q = st.arm_q(ctx)
        checker = ctx.motion.checker(exclude=[item] if step.near else [])
        if step.near:
            result = ctx.motion.cartesian(q, attempt.goals[step.goal], checker)
        else:  # a step to a planned configuration (the library's steps after the release)
            result = ctx.motion.plan(q, attempt.plans[step.name].path[-1], checker, max_checks=run.query_checks(),
                                     seed=run.query_seed())
        run.add("motion", time.perf_counter() - began)
        run.motion(f"{step.name}_replanned", result)
        return result.path if result.solved else None

    def _check(self, item, place, container: bool, intended: Pose, run: ActionRun) -> Outcome:
        """Perceive the slot again: the item must rest where it was released (dropped
        into a basket: anywhere inside it, as the KB's ``inside/2`` says)."""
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
        if observed is None or not fl.release_ok(expected, observed.position):
            return self._not_there(item, seen, run, f"expected at {np.round(expected, 3).tolist()} on {place},")
        return run.ok(f"released {item} on {place}")

    def _not_there(self, item: str, seen: set[str], run: ActionRun, expectation: str) -> Outcome:
        """RELEASE_FAILED: where the item was seen instead; not seen, the KB forgets its pose."""
        observed = self.ctx.kb.pose(item) if item in seen else None
        if observed is None:
            self.ctx.kb.forget_pose(item, self.ctx.clock())
        where = "not seen" if observed is None else f"seen at {np.round(observed.position, 3).tolist()}"
        return run.failed(Cause.RELEASE_FAILED, f"ReleaseObject: {item} {expectation} {where}", (item,))


def _item_goal(ctx: TmiContext, held: HeldState, slot, yaw: float, world_from_ee: Pose) -> Pose:
    """The item's pose at the slot: upright as it stood when picked, turned about the
    vertical so that the hand approaches along ``yaw``; the hand-item relation stays the
    grasp's. ``empty_slot/3`` answers the surface point: the centre is half its height up."""
    item_at_pick = held.picked_at or world_from_ee.compose(held.ee_from_item)
    ee_at_pick = item_at_pick.compose(held.ee_from_item.inverse())
    z_axis = ee_at_pick.matrix()[:3, 2]
    turn = Pose.from_xyz_yaw(0.0, 0.0, 0.0, wrap_angle(yaw - math.atan2(z_axis[1], z_axis[0])))
    rotated = turn.compose(Pose((0, 0, 0), item_at_pick.orientation))
    centre_z = float(slot[2]) + 0.5 * held.size[2] + ctx.params.release_drop_m
    return Pose((float(slot[0]), float(slot[1]), centre_z), rotated.orientation)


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
