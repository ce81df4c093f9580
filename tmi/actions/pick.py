"""PickObject (paper III.B.4, IV.C.3): grasps from the believed cuboid, the yaw-variation
loop over hand variants, every motion planned before anything moves, then execution
with its checks; a failure is explained as a ``Cause``.

A try's hand variants: level first, then tilted downward; each with the hand turned
either way about its approach axis; a tall item also held higher up. The pregrasp lies
outside the furniture's front, so the OMPL motion ends in free space and only the
straight (Cartesian) approach enters the shelf.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from core.geometry import Pose, wrap_angle
from planners.actions import Cause, Outcome

from tmi import failures as fl
from tmi import grasps as gr
from tmi import poses as ps
from tmi import make_safe as rc
from tmi.actions import steps as st
from tmi.actions.base import ActionHandler
from tmi.actions.in_hand import settled_in_hand
from tmi.actions.looking import look, look_closely
from tmi.context import ActionRun, HeldState
from tmi.lying import held_model, top_down
from tmi.library import ActionSpec

__all__ = ["PickObject", "hand_variants", "palm_intrusion", "pregrasp_distance"]

#: the failures after which the next base pose for the item is shifted
_SHIFT_BASE_AFTER = (Cause.MOTION_FAILED, Cause.OUT_OF_REACH, Cause.GRASP_LOST)


class PickObject(ActionHandler):
    """Pick ``item`` (from ``place`` when given, else from where the KB believes it)."""

    required = ("item",)

    def _perform(self, spec: ActionSpec, args: dict, run: ActionRun) -> Outcome:
        item, place = args["item"], args.get("place", "")
        if self.memory.held is not None:
            return run.failed(Cause.MOTION_FAILED, f"PickObject({item}): the hand already holds {self.memory.held.item}")
        look_closely(self.ctx, item, run)
        plan = self.plan(spec, item, place, run)
        outcome = plan if isinstance(plan, Outcome) else self._execute(spec, item, *plan, run)
        failures = self.memory.pick_failures
        if outcome.success:
            failures.pop(item, None)
            self.memory.arm_room.pop(item, None)
        elif outcome.cause is Cause.BLOCKED_BY and run.arm_room:
            self.memory.arm_room[item] = list(run.arm_room)  # a set-aside for it keeps out of it
        if not outcome.success and outcome.cause in _SHIFT_BASE_AFTER:
            failures[item] = failures.get(item, 0) + 1
        return outcome

    # ------------------------------------------------------------ planning
    def plan(self, spec: ActionSpec, item: str, place: str, run: ActionRun):
        """Grasps from the believed cuboid, then the yaw tries; a failure Outcome or the
        plan (pose, size, shape, grasp, try)."""
        ctx = self.ctx
        pose = ctx.kb.pose(item)
        if pose is None:
            return run.failed(Cause.NOT_FOUND, f"PickObject: the KB believes no pose of {item}; FindObj first")
        size = ctx.kb.size(item)
        shape = self._shape_of(item)
        shoulder = ctx.motion.shoulder()
        grasps = gr.synthesize_grasps(pose, size, shoulder[:2], ctx.gripper, shape=shape, object_id=item,
                                      width_noise=ctx.params.grasp_width_noise_m,
                                      min_clearance=ctx.params.min_grasp_clearance_m)
        if not grasps:
            return run.failed(Cause.NO_GRASP, grasps.reason)
        support = place or ps.support_of(ctx.kb.kb, item) or ""
        self.memory.world_signature = self._world_signature()
        tries: list[fl.TryRecord] = []
        max_tries = ctx.params.max_yaw_tries if spec.yaw_variation else 1
        choices = self._choices(grasps, shoulder, max_tries)
        # every yaw with the hand variants that do not push the item first, then those that do
        for pushing in (False, True):
            for grasp, offset in choices:
                variants = hand_variants(grasp, pose, size, ctx.params, ctx.gripper)[pushing]
                if not variants or (run.tries and run.exhausted()):
                    continue
                run.tries += 1
                attempt = self._plan_try(spec, item, support, pose, grasp, offset, variants, run)
                tries.append(attempt.record)
                if attempt.record.stage == "ok":
                    return pose, size, shape, grasp, attempt
        diagnosis = fl.classify_motion_failures(item, tries, occluders=self._occluders(item),
                                                timed_out=run.exhausted())
        return run.failed(diagnosis.cause, f"PickObject: {diagnosis.message}", diagnosis.objects)

    def _choices(self, grasps: gr.GraspSet, shoulder, max_tries: int) -> list[tuple[gr.Grasp, float]]:
        """(grasp, yaw offset) of each try, in order: the yaw schedule over the grasps with
        margin (``TmiParams.min_grasp_clearance_m``), then over the tight ones; a turn of the
        hand that leaves less than the margin (the chord across the fingers grows) waits
        with the tight ones. A tight grasp is tried only when no roomier one can be made:
        fingers with a millimetre to spare push the item away or close on its edge."""
        params = self.ctx.params
        roomy, tight = [], []
        for group in grasps.split(params.min_grasp_clearance_m):
            if not group:
                continue
            for yaw in fl.yaw_schedule(group.initial_yaw, step=params.yaw_step_rad, max_tries=max_tries):
                choice = _grasp_for_yaw(group, yaw, shoulder)
                if choice is None:
                    continue
                play = gr.clearance(choice[0], self.ctx.gripper, choice[1], width_noise=params.grasp_width_noise_m)
                (roomy if play >= params.min_grasp_clearance_m else tight).append(choice)
        ordered, seen = [], set()
        for grasp, offset in roomy + tight:
            key = (grasp.face, round(grasp.approach_yaw + offset, 4))
            if key not in seen:
                seen.add(key)
                ordered.append((grasp, offset))
        return ordered

    def _shape_of(self, item: str) -> str:
        shape = self.ctx.shape_of(item)
        return shape if shape in ("box", "cylinder") else "box"

    def _occluders(self, item: str) -> tuple[str, ...]:
        answers = self.ctx.kb.ask("occludes", "X", item)
        return tuple(sorted({a["X"] for a in answers if a.get("X") and a["X"] != item}))

    def _plan_try(self, spec, item, support, pose, grasp, offset, variants, run) -> st.Try:
        """Goal poses of one try, IK for each, then a plan for every arm step (nothing moves)."""
        ctx, memory = self.ctx, self.memory
        attempt = st.Try(yaw=grasp.approach_yaw + offset)
        records = []
        size = ctx.kb.size(item)
        centre_grasp = grasp
        support_furniture = st.furniture(ctx, support)
        for pitch, raise_by, back in variants:
            moved = raise_by * st.WORLD_Z - back * gr.horizontal_gad(centre_grasp)
            grasp = centre_grasp if not (raise_by or back) else replace(
                centre_grasp, gcp=tuple(float(v) for v in np.asarray(centre_grasp.gcp) + moved))
            for flip in (False, True):
                if records and run.exhausted():
                    break
                key = self._ik_key(item, pose, grasp, offset, pitch, flip) + (round(raise_by, 3), round(back, 3))
                known = memory.ik_failures.get(key)
                if known is not None:  # this variant's IK already failed in this very state
                    records.append(known)
                    continue
                goals = self._goals(support, support_furniture, grasp, offset, pitch, flip)
                held = held_model(ctx.motion, item, goals["grasp"], pose, size, self._shape_of(item),
                                  settle_m=ctx.params.held_settle_m)
                record = st.plan_steps(ctx, memory, spec, attempt, goals, item=item, support=support, held=held,
                                       run=run)
                if self._entry_failed(spec, record, goals) and not run.exhausted():
                    nearer = self._goals(support, support_furniture, grasp, offset, pitch, flip,
                                         pre=ctx.params.pregrasp_min_m)
                    record = self._from_nearer(spec, attempt, goals, nearer, item, support, held, record, run)
                records.append(record)
                if record.stage == "ok":
                    attempt.record = record
                    return attempt
                if record.stage in ("ik", "ik_collision", "line"):
                    memory.ik_failures[key] = record
                if record.stage == "plan":
                    break  # the goals are fine, the motion is not: the other turn will not help
        attempt.record = st.merge_records(attempt.yaw, records)
        return attempt

    def _entry_failed(self, spec, record: fl.TryRecord, goals: dict) -> bool:
        """Whether a try failed on its way in from the pregrasp, not at the grasp: the straight
        line in cannot be followed, or the pregrasp itself has no IK solution, or only ones
        that hit fixed things (nothing movable named), while the grasp lies within the arm's
        reach. Then a nearer entry is another hand variant worth one more try."""
        if record.stage == "line":
            return True
        first = spec.steps_with("arm_plan")[0].name
        return (record.stage in ("ik", "ik_collision") and not record.blockers and record.motion == first
                and self.ctx.motion.reach_to(goals["grasp"].position) <= self.ctx.max_reach)

    def _from_nearer(self, spec, attempt: st.Try, goals: dict, nearer: dict, item, support, held,
                     record: fl.TryRecord, run: ActionRun) -> fl.TryRecord:
        """The try again with the hand entering and leaving ``TmiParams.pregrasp_min_m`` from
        the grasp (``nearer``), when the way in from the pregrasp outside the furniture's front
        failed (``_entry_failed``); the planner's motion to the nearer pregrasp is
        collision-checked like any other. The first record is kept when the entry was already
        that short, or when the nearer one says less (it failed before any line)."""
        far = float(np.linalg.norm(np.subtract(goals["pregrasp"].position, goals["grasp"].position)))
        if far <= self.ctx.params.pregrasp_min_m + 1e-6:
            return record
        retried = st.plan_steps(self.ctx, self.memory, spec, attempt, nearer, item=item, support=support, held=held,
                                run=run)
        return retried if retried.stage in ("ok", "plan", "line") else record

    def _goals(self, support, support_furniture, grasp, offset, pitch, flip, *, pre=None) -> dict[str, Pose]:
        """pregrasp, grasp, lift, postgrasp of one hand variant; ``pre``: how far the hand
        enters from and leaves to (default: outside the furniture's front)."""
        params = self.ctx.params
        pre = pregrasp_distance(self.ctx, support_furniture, grasp, offset) if pre is None else pre
        if pitch and st.board_above(support_furniture, grasp.gcp[2]):
            # a tilted hand enters from nearer: farther out it would meet the board above
            pre = min(pre, params.pregrasp_max_tilted_m)
        grasp_ee = gr.grasp_pose(grasp, offset, flip=flip, pitch=pitch)
        if top_down(grasp):  # from above: down onto it, and straight up with it
            up = np.asarray(grasp.gcp) + params.pregrasp_min_m * st.WORLD_Z
            lifted = gr.lift_pose(grasp, params.lift_m, offset, flip=flip, pitch=pitch)
            return {"pregrasp": Pose(tuple(float(v) for v in up), grasp_ee.orientation), "grasp": grasp_ee,
                    "lift": lifted, "postgrasp": Pose(tuple(float(v) for v in up + params.lift_m * st.WORLD_Z),
                                                      grasp_ee.orientation)}
        # a tilted hand still enters level (just above the grasp height): along its own
        # axis it would come down from near the board above
        entry = (np.asarray(grasp.gcp) - pre * gr.horizontal_gad(grasp, offset)
                 + (params.tilted_entry_raise_m if pitch else 0.0) * st.WORLD_Z)
        return {
            "pregrasp": Pose(tuple(float(v) for v in entry), grasp_ee.orientation),
            "grasp": grasp_ee,
            "lift": gr.lift_pose(grasp, params.lift_m, offset, flip=flip, pitch=pitch),
            "postgrasp": gr.postgrasp_pose(grasp, params.lift_m, pre, offset, flip=flip, pitch=pitch),
        }

    def _ik_key(self, item, pose, grasp, offset, pitch, flip):
        """What an IK verdict depends on: the robot's base, the target's and every other
        body's believed pose, the hand variant. The same key means the same answer."""
        base = self.ctx.robot.base_pose()
        held = self.memory.held.item if self.memory.held else ""
        return (item, tuple(np.round(pose.position, 3)), round(pose.yaw, 2), grasp.face, round(offset, 3),
                round(pitch, 3), flip, tuple(np.round([*base.position[:2], base.yaw], 3)), held,
                self.memory.world_signature)

    def _world_signature(self) -> tuple:
        """The KB's believed item poses (the obstacles the IK checks against come from the
        scene, which follows what was perceived and moved)."""
        poses = ((name, self.ctx.kb.pose(name)) for name in self.ctx.kb.individuals("Item"))
        return tuple((name, tuple(np.round(p.position, 3))) for name, p in poses if p is not None)

    # ------------------------------------------------------------ execution
    def _execute(self, spec, item, pose, size, shape, grasp, attempt: st.Try, run: ActionRun) -> Outcome:  # noqa: PLR0913
        ctx, memory = self.ctx, self.memory
        grasp_ee = attempt.goals["grasp"]
        support = attempt.goals.get("support", "")
        for step in spec.steps:
            if step.primitive == "arm_plan":
                allowed = (item, support) if step.near or step.held else ()
                result = st.follow(ctx, memory, attempt.plans[step.name].path, run, allowed=allowed, phase=step.name)
                failure = rc.execution_failure(ctx, memory, step.name, item, result, run, support=support)
                if failure is not None and step.held and memory.held is not None \
                        and failure.cause in (Cause.BLOCKED_BY, Cause.MOTION_FAILED) and st.holds(ctx, item, grasp.width):
                    return self._stuck_on_way_out(item, support, grasp, attempt, failure, run)
                if failure is not None:
                    return failure
            elif step.primitive == "gripper_close":
                st.gripper(ctx, run, opening=False)
                # the hand now holds the item: it moves with the hand from here on
                # where the palm and the pads touch it says where it really sits (in_hand)
                memory.held = settled_in_hand(ctx, HeldState(item, grasp_ee.inverse().compose(pose), size, shape, pose),
                                              ctx.robot.ee_pose())
            elif step.primitive == "check_grasp" and not st.holds(ctx, item, grasp.width):
                return self._lost(item, pose, run, "after closing the gripper")
        return self._picked(item, pose, grasp, attempt, run)

    def _lost(self, item: str, pose, run: ActionRun, when: str) -> Outcome:
        """The grasp missed or slipped: the hand is made safe, then where the item stood is
        looked at again, so the KB knows where it is now (or that it is not seen) before the
        replan, and what may hide another item there is known again."""
        outcome = rc.grasp_lost(self.ctx, self.memory, item, run, when)
        look(self.ctx, np.asarray(pose.position), run)
        return outcome

    def _stuck_on_way_out(self, item, support, grasp, attempt: st.Try, failure: Outcome, run: ActionRun) -> Outcome:
        """Stopped on a neighbour while carrying the item out: freed and carried home, or
        let go over its shelf, or (stuck in the hand) the KB is told it is held."""
        ctx, memory = self.ctx, self.memory
        if rc.free_and_carry(ctx, memory, support, attempt.goals.get("postgrasp"), failure.objects, run):
            return self._picked(item, memory.held.picked_at if memory.held else None, grasp, attempt, run)
        if rc.over(ctx, support):
            return rc.let_go(ctx, memory, item, failure, run)
        st.tell_held(ctx, item)  # the hand does hold it (stuck): the planner must put it down
        return failure

    def _picked(self, item: str, pose, grasp: gr.Grasp, attempt: st.Try, run: ActionRun) -> Outcome:
        if not st.holds(self.ctx, item, grasp.width):
            if pose is None:
                return rc.grasp_lost(self.ctx, self.memory, item, run, "after lifting it")
            return self._lost(item, pose, run, "after lifting it")
        st.tell_held(self.ctx, item)
        return run.ok(f"picked {item} at yaw {math.degrees(attempt.yaw):.0f} deg after {run.tries} tries")


def pregrasp_distance(ctx, furniture: ps.Furniture | None, grasp: gr.Grasp, offset: float) -> float:
    """How far the pregrasp backs off from the GCP: the fingertips outside the front
    face of the furniture the target stands on (at least ``pregrasp_min_m``)."""
    params = ctx.params
    if furniture is None:
        return params.pregrasp_min_m
    h = gr.horizontal_gad(grasp, offset)[:2]
    into = -float(h @ ps.front_normal(furniture))  # cosine between the approach and the inward normal
    if into < 0.3:
        return params.pregrasp_min_m
    depth = furniture.front_x - float(ps.local_xy(furniture, grasp.gcp)[0])
    return float(np.clip(depth / into + params.pregrasp_outside_m, params.pregrasp_min_m, params.pregrasp_max_m))


def _grasp_for_yaw(grasps: gr.GraspSet, yaw: float, shoulder) -> tuple[gr.Grasp, float] | None:
    """The grasp that reaches approach ``yaw`` with the smallest turn of the hand, if any."""
    best = None
    for g in grasps:
        offset = wrap_angle(yaw - g.approach_yaw)
        if abs(offset) > g.yaw_range + 1e-9:
            continue
        gad = np.array([math.cos(yaw), math.sin(yaw)])
        if not top_down(g) and gad @ (np.asarray(g.gcp[:2]) - np.asarray(shoulder[:2])) <= 0:
            continue  # a side grasp turned away from the robot (from above, any turn faces it)
        if best is None or abs(offset) < abs(best[1]):
            best = (g, offset)
    return best


def hand_variants(grasp: gr.Grasp, pose: Pose, size, params,
                  gripper: gr.GripperModel) -> tuple[list[tuple[float, float, float]], list[tuple[float, float, float]]]:
    """(the hand variants that do not push the item, those that do), each a list of (pitch,
    raise, back), for ``grasp`` of the item at ``pose`` (its cuboid's centre) of ``size``:
    level, tilted, (tall) held higher.

    A tilted palm leans into the item's near face above the fingers (``palm_intrusion``).
    A tall item (``params.tall_item_m``) it tips over, or leaves askew in the hand, before
    the fingers close: for one, the variants whose palm stays clear come first, then the
    tilted ones going in ``back`` metres less deep so that their palm stays clear too (left
    out when less than ``params.tilted_min_enclosed_fraction`` of the item's depth would be
    between the fingers); the tilted ones at full depth are the pushing ones, tried at every
    yaw only after every yaw's others (under a board, what else reaches it). A shorter item
    keeps every variant in the first list, as it always had them."""
    if grasp.pitches:  # a grasp taken at its own pitches only (from above: a lying cylinder)
        return [(pitch, 0.0, 0.0) for pitch in grasp.pitches], []
    height = float(size[2]) if size else 0.0
    tall = height >= params.tall_item_m
    variants = [(pitch, 0.0) for pitch in params.pick_pitches_rad]
    if tall:  # the wrist clears the board below
        variants.append((0.0, params.tall_raise_fraction * height))
    insert = float((np.asarray(grasp.gcp) - np.asarray(pose.position)) @ gr.horizontal_gad(grasp))
    top = float(pose.position[2]) + 0.5 * height - float(grasp.gcp[2])
    clear, shallower, pushing = [], [], []
    for pitch, raise_by in variants:
        into = palm_intrusion(0.5 * grasp.depth + insert, top - raise_by, pitch, finger_depth=gripper.finger_depth,
                              half_thickness=params.hand_half_thickness_m)
        if into <= 0.0 or not tall:
            clear.append((pitch, raise_by, 0.0))
            continue
        back = into + gripper.palm_clearance
        if 0.5 * grasp.depth + insert - back >= params.tilted_min_enclosed_fraction * grasp.depth:
            shallower.append((pitch, raise_by, back))
        pushing.append((pitch, raise_by, 0.0))
    return clear + shallower, pushing

def palm_intrusion(ahead_m: float, top_m: float, pitch: float, *, finger_depth: float, half_thickness: float) -> float:
    """How far the palm of a hand tilted ``pitch`` radians downward at a grasp reaches past
    the item's near face (0 when it stays in front of it).

    ``ahead_m``: the near face's distance back from the fingertips along the level approach;
    ``top_m``: the item's top above the fingertips. The palm lies ``finger_depth`` behind the
    tips across the approach axis, ``half_thickness`` either side of it; tilted, its upper
    half leans forward by ``sin(pitch)`` per metre up it, toward the item, so it meets the near
    face wherever the item stands up to that height."""
    c, s = math.cos(pitch), math.sin(pitch)
    # the highest palm point still below the item's top (along the palm: up and forward)
    up = min(half_thickness, (top_m - finger_depth * s) / c)
    if up < -half_thickness:
        return 0.0                                  # the whole palm is above the item
    return max(0.0, -finger_depth * c + up * s + ahead_m)
