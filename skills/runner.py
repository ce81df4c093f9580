"""The learned shaking skill on the Engine's robot: a ``tmi.interfaces.SkillRunner``.

``ShakeRunner`` is built with the Engine's world when a policy file was learned for the
scene (``skills.policy``). A scene item is a box or a cylinder, so the container the
policy names (``task["container"]``) stands in the scene file as a box of its size; the
runner builds the real one in its place when the Engine is built: an open thin-walled box
with a handle and its cubes (``skills.shaking.ShakeRig``, from the policy's task
parameters), upright on the furniture the item stands on. ``run("shake", item, place)``
grasps the handle and lifts the container into the held pose over the collection area,
runs the learned policy from the centre state (at most ``max_moves`` moves, a count), and
looks: the container is empty when the camera sees all its cubes lying on the area.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.errors import PolicyFileError
from core.geometry import Pose
from skills.policy import SkillPolicy
from skills.shake_params import STATES, ShakeParams
from skills.shaking import TIME_STEP, ShakeRig

LIFT_M = 0.12          # straight up off the table before turning the container
LIFT_S = 1.0
TURN_S = 2.5           # slow, so the cubes slide onto the wall that becomes the floor
SETTLE_S = 0.3


@dataclass(frozen=True)
class ShakeResult:
    success: bool
    phase: str
    contents: int
    contents_out: int
    moves: int
    sim_time_s: float
    message: str = ""
    held: bool = True        # the hand still holds the container (False: put back where it stood)


class ShakeRunner:
    """Runs ``policy`` (learned for this scene) on the Engine's ``world``."""

    def __init__(self, world, scene, policy: SkillPolicy):
        self.world, self.policy = world, policy
        task = dict(policy.task)
        container = task.pop("container", None)
        ids = [item.id for item in scene.items]
        if container not in ids:
            raise PolicyFileError(f"policy for {policy.scene}: task.container {container!r} is not an item of the "
                                  f"scene; items: {', '.join(ids) or 'none'}")
        self.container_id = container
        self.params = ShakeParams.from_mapping(task, source=f"policy for {policy.scene}: task")
        if len(policy.actions) != len(STATES):
            raise PolicyFileError(f"policy for {policy.scene}: {len(policy.actions)} states, the shaking task has "
                                  f"{len(STATES)}")
        at = scene.item_world_pose(container)
        inner_z, wall = self.params.container_inner_m[2], self.params.container_wall_m
        top = at.position[2] - scene.item_by_id(container).size[2] / 2
        upright = Pose((at.position[0], at.position[1], top + wall + inner_z / 2 + 0.001), (0.0, 0.0, 0.0, 1.0))
        self.rig = ShakeRig(world, self.params, start=upright, seed=world.seed)
        world.replace_body(container, self.rig.container)   # the box that stood for it in the scene file goes
        world.settle(SETTLE_S)

    def skills(self) -> tuple[str, ...]:
        return ("shake",)

    def run(self, skill: str, item: str, place: str, *, seed: int) -> ShakeResult:
        contents, rig = self.params.cubes, self.rig
        if skill != "shake" or item != self.container_id:
            return ShakeResult(False, "grasp_and_lift", contents, 0, 0, 0.0,
                               f"the learned skill shakes {self.container_id}, not {item}")
        steps = 0
        standing = rig.pose
        rig.grasp()
        lifted = Pose(tuple(np.asarray(rig.pose.position) + (0.0, 0.0, LIFT_M)), rig.pose.orientation)
        steps += rig.transfer(lifted, LIFT_S)
        steps += rig.transfer(rig.held_pose(0), TURN_S)
        steps += rig.wait(SETTLE_S)
        out, state, moves = rig.count_out(), 0, 0
        lifted_out = out                             # cubes that fell while it was lifted and turned
        while out < contents and moves < self.params.max_moves:
            speed, target = divmod(self.policy.action(state), len(STATES))
            steps += rig.move(state, target, speed)
            state, moves = target, moves + 1
            out = max(out, rig.count_out())
        steps += rig.wait(SETTLE_S)
        out = max(out, rig.count_out(verify=True))  # verify: look from both viewpoints once the cubes are at rest
        seconds = steps * TIME_STEP
        if out >= contents:
            return ShakeResult(True, "verify_empty", contents, out, moves, seconds,
                               f"seen empty ({lifted_out} out while lifting, the rest shaken out)")
        steps += self._put_down(standing)
        return ShakeResult(False, "verify_empty", contents, out, moves, steps * TIME_STEP,
                           f"{contents - out} still inside after the learned policy's {moves} moves; "
                           f"put it back on {place}", held=False)

    def _put_down(self, standing: Pose) -> int:
        """Back over where it stood, upright again, down, and let go of the handle."""
        rig = self.rig
        above = Pose(tuple(np.asarray(standing.position) + (0.0, 0.0, LIFT_M)), standing.orientation)
        steps = rig.transfer(above, TURN_S) + rig.transfer(standing, LIFT_S)
        rig.release()
        return steps + rig.wait(SETTLE_S)
