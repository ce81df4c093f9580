"""HangOn: hang the held item by its aperture on a peg of another item (a learned hanging task's goal).

The pose comes from the learned relations (``learn``): the peg must be inside the item's
hole, the hole below the peg and the mass centre below it. So the item is turned until its
hole faces along the peg, carried in front of the peg's tip with the aperture centred on
the peg (``prerelease``), pushed along the peg in a straight line until the hole is over
the peg's middle (``thread``), lowered until the hole's top is ``hang_clear_m`` above the
peg's top (``release``), and let go: the hole's top comes down on the peg and the item
hangs with its mass centre below it. The open hand backs out along the peg (``retreat``).

Where the pegs and the hole are is what perception saw of them when the task was grounded
(``knowplan.learning`` tells it): ``seen_feature(Individual, Kind, X, Y, Z, Top, Yaw,
Extent)``, a feature's centre, top height, the world yaw of its axis (a peg: its outward
direction; a hole: its normal) and its length along it, and ``seen_at(Individual, X, Y, Z,
Yaw)``, the individual's pose then. A peg stays where it was seen (the rail is not moved);
the hole moves with the item, so it is taken relative to where the item was seen and carried
with the grasp. Each peg is a slot (nearest the shoulder first), each try turns the item by
``yaw_step_rad`` about the peg's axis line (``max_yaw_tries``); the look at the end checks
the item hangs where it was let go.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from core.geometry import Pose, quaternion_from_yaw
from planners.actions import Cause, Outcome

from tmi import failures as fl
from tmi import make_safe as rc
from tmi.actions import steps as st
from tmi.actions.looking import look
from tmi.actions.release import ReleaseObject
from tmi.context import ActionRun
from tmi.library import ActionSpec

__all__ = ["HangOn", "SEEN_AT", "SEEN_FEATURE", "Peg", "hang_goals", "hole_of", "pegs_of"]

SEEN_FEATURE = "seen_feature"
SEEN_AT = "seen_at"
HANG_CLEAR_M = 0.004        # the hole's top above the peg's top when the hand opens
THREAD_BEYOND_M = 0.06      # the aperture starts this far out beyond the peg's tip
RETREAT_M = 0.1             # the open hand backs out along the peg this far
HANG_TOLERANCE_M = 0.04     # the item seen within this of where it was let go (it swings)


@dataclass(frozen=True)
class Peg:
    """A peg in the world: its centre, its top's height, its outward direction, its length."""

    centre: np.ndarray
    top: float
    outward: np.ndarray
    length: float


def _features(ctx, individual: str, kind: str) -> list[dict]:
    ctx.kb.kb.declare_told(SEEN_FEATURE, 8)
    return ctx.kb.ask(SEEN_FEATURE, individual, kind, "X", "Y", "Z", "Top", "Yaw", "Extent")


def pegs_of(ctx, onto: str) -> list[Peg]:
    """The pegs seen on ``onto``, where they were seen."""
    pegs = []
    for row in _features(ctx, onto, "peg"):
        yaw = float(row["Yaw"])
        pegs.append(Peg(np.array([row["X"], row["Y"], row["Z"]], float), float(row["Top"]),
                        np.array([math.cos(yaw), math.sin(yaw), 0.0]), float(row["Extent"])))
    return pegs


def hole_of(ctx, item: str) -> dict | None:
    """The item's highest hole (it holds the item best) relative to where the item was seen:
    ``Z`` and ``Top`` above its centre, ``Yaw`` of its normal from the item's yaw."""
    ctx.kb.kb.declare_told(SEEN_AT, 5)
    at = ctx.kb.ask(SEEN_AT, item, "X", "Y", "Z", "Yaw")
    holes = _features(ctx, item, "hole")
    if not at or not holes:
        return None
    hole, at = max(holes, key=lambda h: float(h["Top"])), at[0]
    return {"Z": float(hole["Z"]) - float(at["Z"]), "Top": float(hole["Top"]) - float(at["Z"]),
            "Yaw": float(hole["Yaw"]) - float(at["Yaw"])}


def hang_goals(peg: Peg, hole: dict, yaw: float, item_from_ee: Pose) -> dict[str, Pose]:
    """The hand poses (and the item's hanging pose) for hanging the item turned to ``yaw``
    by the hole ``hole`` (its offsets from the item's centre) on ``peg``."""
    hole_centre_z, hole_top_z = float(hole["Z"]), float(hole["Top"])
    quaternion = quaternion_from_yaw(yaw)
    # the hole's middle over the peg's middle; its top just above the peg's top
    hang = np.array([peg.centre[0], peg.centre[1], peg.top + HANG_CLEAR_M - hole_top_z])
    threaded = hang.copy()
    threaded[2] = peg.centre[2] - hole_centre_z              # the aperture centred on the peg
    before = threaded + peg.outward * (peg.length / 2 + THREAD_BEYOND_M)
    item = {name: Pose(tuple(float(v) for v in at), quaternion) for name, at in
            (("item_goal", hang), ("thread_item", threaded), ("before_item", before))}
    release = item["item_goal"].compose(item_from_ee)
    retreat = np.asarray(release.position) + peg.outward * RETREAT_M
    return {"prerelease": item["before_item"].compose(item_from_ee),
            "thread": item["thread_item"].compose(item_from_ee), "release": release,
            "retreat": Pose(tuple(float(v) for v in retreat), release.orientation), "item_goal": item["item_goal"]}


class HangOn(ReleaseObject):
    """Hang the held ``item`` on a peg of ``onto`` (which stands on ``place``)."""

    required = ("item", "onto", "place")

    def _perform(self, spec: ActionSpec, args: dict, run: ActionRun) -> Outcome:
        ctx, memory = self.ctx, self.memory
        item, onto = args["item"], args["onto"]
        refused = rc.check_held(ctx, memory, item, run, "HangOn", "before hanging it")
        if refused is not None:
            return refused
        held = memory.held
        pegs, hole = pegs_of(ctx, onto), hole_of(ctx, item)
        if not pegs or hole is None:
            what = "no peg of " + onto if not pegs else f"no hole of {item}"
            return run.failed(Cause.NOT_FOUND, f"HangOn: {what} was seen; ground the task by looking first",
                              (onto if not pegs else item,))
        shoulder = np.asarray(ctx.motion.shoulder(), float)
        tries: list[fl.TryRecord] = []
        max_tries = ctx.params.max_yaw_tries if spec.yaw_variation else 1
        item_from_ee = held.ee_from_item.inverse()
        for peg in sorted(pegs, key=lambda g: float(np.linalg.norm(g.centre[:2] - shoulder[:2])))[:ctx.params.release_slots]:
            along = self._item_yaw(peg, float(hole["Yaw"]), item_from_ee)
            for yaw in fl.yaw_schedule(along, step=ctx.params.yaw_step_rad, max_tries=max_tries):
                if run.tries and run.exhausted():
                    break
                run.tries += 1
                attempt = st.Try(yaw=yaw)
                goals = hang_goals(peg, hole, yaw, item_from_ee)
                held_model = ctx.motion.held(item, goals["release"], goals["item_goal"])
                attempt.record = st.plan_steps(ctx, memory, spec, attempt, goals, item=item, support="",
                                               held=held_model, run=run)
                tries.append(attempt.record)
                if attempt.record.stage == "ok":
                    attempt.goals["item_goal"] = goals["item_goal"]
                    return self._execute(spec, item, onto, False, attempt, run)
        diagnosis = fl.classify_motion_failures(item, tries, timed_out=run.exhausted())
        return run.failed(diagnosis.cause, f"HangOn: {diagnosis.message}", diagnosis.objects)

    @staticmethod
    def _item_yaw(peg: Peg, hole_yaw: float, item_from_ee: Pose) -> float:
        """The item's yaw that turns its hole's normal along the peg, of the two the one that
        keeps the hand on the tip's side (its approach pointing along the peg, to the board)."""
        peg_yaw = math.atan2(peg.outward[1], peg.outward[0])
        best, score = 0.0, -math.inf
        for flip in (0.0, math.pi):
            # the hole's normal is told relative to the item's yaw when it was seen
            yaw = peg_yaw - hole_yaw + flip
            hand = Pose((0.0, 0.0, 0.0), quaternion_from_yaw(yaw)).compose(item_from_ee)
            approach = hand.matrix()[:3, 2]
            value = float(-approach @ peg.outward)
            if value > score:
                best, score = yaw, value
        return best

    def _check(self, item, place, container: bool, intended: Pose, run: ActionRun, *, aside_for: str = "") -> Outcome:
        """Look at the peg: the item must hang where it was let go (dropped by the clearance);
        ``aside_for`` (a set-aside's beneficiary) does not apply: nothing is hung aside."""
        ctx = self.ctx
        expected = np.asarray(intended.position) - np.array([0.0, 0.0, HANG_CLEAR_M])
        seen = look(ctx, expected, run)
        observed = ctx.kb.pose(item) if item in seen else None
        if observed is None or float(np.linalg.norm(np.asarray(observed.position) - expected)) > HANG_TOLERANCE_M:
            return self._not_there(item, seen, run, f"expected hanging at {np.round(expected, 3).tolist()} on {place},")
        ctx.kb.tell_fact("hung_on", item, place)
        return run.ok(f"hung {item} on {place}")
