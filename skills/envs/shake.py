"""The bag-shaking task of seed 001 in PyBullet, as a Gymnasium environment.

The fixed Panda of the tabletop holds an open container (a thin-walled box with a handle
on its back wall) with five small cubes over the table, the collection area; the container
is tilted so its opening faces away from the robot (``ShakeParams.tilt_deg``) and friction
keeps the cubes in while it is still. Observation: the gripper's state among Table I's 19
(``skills.shake_params.STATES``); action: a target state and a speed (slow or fast). A move
follows a minimum-jerk path (``skills.shaking.ShakeRig``: the physics and the counting).
The reward is the cubes that came out during the move per simulated second, counted by
perception (a workspace camera's depth and segmentation): nothing reads the cubes' poses
from the simulator.

The episode ends when all cubes are out (success) or after ``max_moves`` moves. Every
limit counts physics steps, so a seed gives the same episode on a busy machine.

Setup is not learned: the container is put in the hand in its held pose at construction
(the grasp and the lift are the tabletop's PickObject; this env is about the shaking).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pybullet as p
from gymnasium import spaces

from core.errors import SkillError
from sim import SimWorld
from skills.shake_params import STATE_NAMES, STATES, ShakeParams
from skills.shaking import TIME_STEP, ShakeRig


class ShakeEnv(gym.Env):
    """Shaking a container empty; ``scene``: the tabletop scene (a clear table in front of a
    fixed Panda, default ``tabletop_shake``); ``params``: ``ShakeParams`` or a mapping;
    ``container``: the scene item that stands for the container (a box in the scene file),
    taken out of this world since the env builds the real one in the hand."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, scene="tabletop_shake", *, params: ShakeParams | dict | None = None,
                 render_mode: str | None = None, container: str | None = None):
        self.params = params if isinstance(params, ShakeParams) else ShakeParams.from_mapping(params)
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(len(STATES))
        self.action_space = spaces.Discrete(self.params.n_actions)
        self.world = SimWorld(scene)
        self.client = self.world.client
        try:
            if container is not None:
                self.world.remove_object(container)
            self.rig = ShakeRig(self.world, self.params)
        except BaseException:
            self.world.close()
            raise
        self.rig.grasp()
        self.rig.wait(self.params.settle_s)
        self.cubes, self.container = self.rig.cubes, self.rig.container
        self._base_state = p.saveState(physicsClientId=self.client)
        self.state, self.moves, self.out, self.steps = 0, 0, 0, 0

    def count_out(self) -> int:
        return self.rig.count_out()

    # ------------------------------------------------------------ gymnasium
    def reset(self, *, seed: int | None = None, options=None):
        super().reset(seed=seed)
        p.restoreState(self._base_state, physicsClientId=self.client)
        self.rig.place(self.rig.held_pose(0))
        self.rig.refill(np.random.default_rng(seed))
        self.state, self.moves = 0, 0
        self.rig.wait(self.params.settle_s)
        self.steps = 0
        self.out = self.count_out()
        return self.state, self._info()

    def step(self, action):
        if not self.action_space.contains(action):
            raise SkillError(f"ShakeEnv.step: expected an action in 0..{self.action_space.n - 1}, got {action!r}")
        speed, target = divmod(int(action), len(STATES))
        steps = self.rig.move(self.state, target, speed)
        self.steps += steps
        self.state, self.moves = target, self.moves + 1
        seen = self.count_out()
        new = max(0, seen - self.out)          # a cube on the table stays out: a hidden one is not back in
        self.out = max(self.out, seen)
        terminated = self.out >= self.params.cubes
        truncated = not terminated and self.moves >= self.params.max_moves
        return self.state, new / (steps * TIME_STEP), terminated, truncated, self._info(success=terminated)

    def _info(self, success: bool = False) -> dict:
        return {"success": success, "cubes_out": self.out, "moves": self.moves, "sim_time_s": self.steps * TIME_STEP,
                "state_name": STATE_NAMES[self.state]}

    def render(self):
        eye, target = (1.6, -1.2, 1.6), self.params.centre_m
        view = p.computeViewMatrix(list(eye), list(target), [0, 0, 1], physicsClientId=self.client)
        projection = p.computeProjectionMatrixFOV(60, 4 / 3, 0.05, 6.0, physicsClientId=self.client)
        _, _, rgb, _, _ = p.getCameraImage(320, 240, view, projection, renderer=p.ER_TINY_RENDERER,
                                           physicsClientId=self.client)
        return np.asarray(rgb, np.uint8).reshape(240, 320, 4)[:, :, :3]

    def close(self):
        self.world.close()


__all__ = ["ShakeEnv"]
