"""ShakeOut: shake a container's contents out with a learned skill and look that it is empty.

The seed's task (Kartoun, Stern, Edan): grasp a bag, lift it over the collection area,
shake its contents out in minimum time, verify. The TMI does not know how to shake: the
skill runner (``tmi.interfaces.SkillRunner``; ``skills.runner`` over the simulator, wired
by ``knowplan``) grasps and lifts the container, runs the learned policy and counts by
looking what came out. The handler turns its result into the Outcome and the KB's
observations: the hand holds the container afterwards (the skill keeps it lifted).
"""

from __future__ import annotations

from core.geometry import Pose
from planners.actions import Cause, Outcome

from tmi.actions.base import ActionHandler
from tmi.actions.steps import tell_held
from tmi.context import ActionRun, HeldState
from tmi.library import ActionSpec

__all__ = ["ShakeOut", "SKILL"]

SKILL = "shake"


class ShakeOut(ActionHandler):
    required = ("robot", "item", "place")

    def _perform(self, spec: ActionSpec, args: dict[str, str], run: ActionRun) -> Outcome:
        item, place = args["item"], args["place"]
        runner = self.ctx.skills
        if runner is None or SKILL not in runner.skills():
            return run.failed(Cause.MOTION_FAILED, f"ShakeOut({item}): no learned shaking skill is wired for this "
                                                   f"scene (learn one: knowplan learn-skill shake SCENE)")
        if self.memory.held is not None:
            return run.failed(Cause.MOTION_FAILED, f"ShakeOut({item}): the hand holds {self.memory.held.item}")
        run.tries += 1
        result = runner.run(SKILL, item, place, seed=run.query_seed())
        run.motions.append({"kind": "skill", "status": "SUCCEEDED" if result.success else "FAILED",
                            "time_s": float(result.sim_time_s), "checks": 0, "planner": SKILL,
                            "phase": result.phase, "moves": int(result.moves), "contents_out": int(result.contents_out),
                            "contents": int(result.contents)})
        if result.phase == "grasp_and_lift" and not result.success:
            return run.failed(Cause.MOTION_FAILED, f"ShakeOut({item}): {result.message}")
        if getattr(result, "held", True):          # the skill keeps the container lifted in the hand
            tell_held(self.ctx, item)
            size = self.ctx.kb.a_priori_size(item) or (0.0, 0.0, 0.0)
            self.memory.held = HeldState(item, Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)), tuple(size))
        if not result.success:
            return run.failed(Cause.MOTION_FAILED, f"ShakeOut({item}): {result.contents_out} of {result.contents} "
                                                   f"seen out after {result.moves} moves: {result.message}")
        self.ctx.kb.tell_fact("emptied", item)
        return run.ok(f"shook all {result.contents} out of {item} in {result.moves} moves "
                      f"({result.sim_time_s:.2f} s simulated) and saw it empty: {result.message}")
