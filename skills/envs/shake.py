"""The bag-shaking task of seed 001 in PyBullet, as a Gymnasium environment.

The fixed Panda of the tabletop holds an open container (a thin-walled box with a handle
under its bottom) with five small cubes over the table, the collection area; the container
is tilted so its opening faces away from the robot (``ShakeParams.tilt_deg``) and friction
keeps the cubes in while it is still. Observation: the gripper's state among Table I's 19
(``skills.shake_params.STATES``); action: a target state and a speed (slow or fast). A move
follows a minimum-jerk path; the container is a dynamic body pulled along it by a stiff
constraint, the arm follows by inverse kinematics, and the cubes only feel the container's
walls: whether they slide out is physics. The reward is the cubes that came out during the
move per simulated second, counted by perception: the robot's camera renders depth and a
segmentation mask (the project's stand-in for a detector, as in ``sim.perception``), each
cube's pixels are back-projected to world points, and a cube counts as out when it is seen
lying on the collection area. Nothing reads the cubes' poses from the simulator.

The episode ends when all cubes are out (success) or after ``max_moves`` moves. Every
limit counts physics steps, so a seed gives the same episode on a busy machine.

Setup is not learned: the container is put in the hand in its held pose at construction
(the grasp and the lift are the tabletop's PickObject; this env is about the shaking).
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pybullet as p
from gymnasium import spaces

from core.errors import SkillError
from core.geometry import Pose
from sim import SimWorld
from skills.shake_params import SPEEDS, STATE_NAMES, STATES, ShakeParams

TIME_STEP = 1.0 / 240.0
HAND_DOWN = tuple(p.getQuaternionFromEuler((math.pi, 0.0, 0.0)))   # approach axis (z) pointing down
CONSTRAINT_FORCE_N = 400.0


class ShakeEnv(gym.Env):
    """Shaking a container empty; ``scene``: the tabletop scene (a clear table in front of a
    fixed Panda, default ``tabletop_shake``); ``params``: ``ShakeParams`` or a mapping."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, scene="tabletop_shake", *, params: ShakeParams | dict | None = None,
                 render_mode: str | None = None):
        self.params = params if isinstance(params, ShakeParams) else ShakeParams.from_mapping(params)
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(len(STATES))
        self.action_space = spaces.Discrete(self.params.n_actions)
        self.world = SimWorld(scene)
        self.client = self.world.client
        self.area = self._collection_area()
        self._build()
        self._base_state = p.saveState(physicsClientId=self.client)
        self.state, self.moves, self.out, self.steps = 0, 0, 0, 0

    # ------------------------------------------------------------------ setup
    def _collection_area(self):
        """The furniture under the container's centre state: (pose, half depth, half width, top z)."""
        x, y, _ = self.params.centre_m
        for furniture in self.world.scene.furniture:
            pose = Pose.from_xyz_yaw(furniture.pose.x, furniture.pose.y, 0.0, furniture.pose.yaw)
            local = pose.inverse().transform_point((x, y, 0.0))
            depth, width, _ = furniture.size
            if abs(local[0]) <= depth / 2 and abs(local[1]) <= width / 2:
                return pose, depth / 2, width / 2, float(furniture.levels[-1])
        raise SkillError(f"scene {self.world.scene.name}: no furniture under the shaking centre "
                         f"{list(self.params.centre_m)} (ShakeParams.centre_m) to collect the cubes on")

    def _build(self) -> None:
        prm = self.params
        wx, wy, wz = prm.container_inner_m
        t = prm.container_wall_m
        boxes = [((0, 0, -wz / 2 - t / 2), (wx + 2 * t, wy + 2 * t, t)),          # bottom
                 ((wx / 2 + t / 2, 0, 0), (t, wy + 2 * t, wz)), ((-wx / 2 - t / 2, 0, 0), (t, wy + 2 * t, wz)),
                 ((0, wy / 2 + t / 2, 0), (wx, t, wz)), ((0, -wy / 2 - t / 2, 0), (wx, t, wz)),
                 ((0, 0, -wz / 2 - t - prm.handle_length_m / 2), (prm.handle_width_m, prm.handle_width_m,
                                                                 prm.handle_length_m))]       # handle
        halves = [[s / 2 for s in size] for _, size in boxes]
        centres = [list(c) for c, _ in boxes]
        collision = p.createCollisionShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=halves,
                                                collisionFramePositions=centres, physicsClientId=self.client)
        visual = p.createVisualShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=halves, visualFramePositions=centres,
                                          rgbaColors=[[0.2, 0.5, 0.8, 1.0]] * len(boxes), physicsClientId=self.client)
        self.held_orientation = tuple(p.getQuaternionFromEuler((0.0, math.radians(prm.tilt_deg), 0.0)))
        self.container = p.createMultiBody(prm.container_mass_kg, collision, visual, list(prm.centre_m),
                                           list(self.held_orientation), physicsClientId=self.client)
        p.changeDynamics(self.container, -1, lateralFriction=prm.cube_friction, physicsClientId=self.client)
        self.handle_from_container = np.array([0.0, 0.0, -wz / 2 - t - prm.handle_length_m / 2])
        self.constraint = p.createConstraint(self.container, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0],
                                             list(prm.centre_m), childFrameOrientation=list(self.held_orientation),
                                             physicsClientId=self.client)
        p.changeConstraint(self.constraint, maxForce=CONSTRAINT_FORCE_N, physicsClientId=self.client)
        half = prm.cube_size_m / 2
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=[half] * 3, physicsClientId=self.client)
        look = p.createVisualShape(p.GEOM_BOX, halfExtents=[half] * 3, rgbaColor=[0.9, 0.7, 0.3, 1],
                                   physicsClientId=self.client)
        self.cubes = []
        for position in self._cube_slots(np.random.default_rng(0)):
            cube = p.createMultiBody(prm.cube_mass_kg, shape, look, list(position), list(self.held_orientation),
                                     physicsClientId=self.client)
            p.changeDynamics(cube, -1, lateralFriction=prm.cube_friction, physicsClientId=self.client)
            self.cubes.append(cube)
        robot = self.world.robot
        for link in range(-1, p.getNumJoints(robot.body, physicsClientId=self.client)):
            for body in [self.container, *self.cubes]:   # the hand holds the handle; the arm moves kinematically
                p.setCollisionFilterPair(robot.body, body, link, -1, 0, physicsClientId=self.client)
        robot.set_gripper(prm.handle_width_m)
        self._place(np.asarray(prm.centre_m, float))
        self.world.step(int(prm.settle_s / TIME_STEP))

    def _cube_slots(self, rng) -> list[np.ndarray]:
        """Cube centres resting on the container's lowest wall (its local +x wall when held),
        spread over the wall, each displaced by up to ``jitter_m``."""
        prm = self.params
        wx, wy, wz = prm.container_inner_m
        c = prm.cube_size_m
        lanes_y = np.linspace(-(wy - c) / 2, (wy - c) / 2, 2)
        rows_z = np.linspace(-(wz - c) / 2, (wz - c) / 2 - c, 3)
        slots = [(y, z) for z in rows_z for y in lanes_y][:prm.cubes]
        while len(slots) < prm.cubes:                      # more cubes than places on the wall: a second layer
            y, z = slots[len(slots) % 6]
            slots.append((y, z + 1e-3 * len(slots)))
        pose = Pose(tuple(prm.centre_m), self.held_orientation)
        out = []
        for index, (y, z) in enumerate(slots):
            layer = index // 6
            local = np.array([wx / 2 - c / 2 - 0.002 - layer * c * 1.05, y, z])
            local[1:] += rng.uniform(-prm.jitter_m, prm.jitter_m, 2) * 0.5
            out.append(pose.transform_point(local))
        return out

    # --------------------------------------------------------------- motion
    def position_of(self, state: int) -> np.ndarray:
        axis, steps = STATES[state]
        offset = np.zeros(3)
        if axis != "C":
            offset["XYZ".index(axis)] = steps * self.params.step_m
        return np.asarray(self.params.centre_m, float) + offset

    def _place(self, centre: np.ndarray) -> None:
        """Move the constraint's target to ``centre`` and the arm's hand to the handle."""
        p.changeConstraint(self.constraint, jointChildPivot=list(centre),
                           jointChildFrameOrientation=list(self.held_orientation), maxForce=CONSTRAINT_FORCE_N,
                           physicsClientId=self.client)
        robot = self.world.robot
        handle = Pose(tuple(centre), self.held_orientation).transform_point(self.handle_from_container)
        solution = p.calculateInverseKinematics(robot.body, robot.ee_link, list(handle), list(HAND_DOWN),
                                                maxNumIterations=20, physicsClientId=self.client)
        robot.set_arm_configuration(np.asarray(solution[:7]))

    def _move(self, start: np.ndarray, goal: np.ndarray, seconds: float) -> None:
        steps = max(1, int(round(seconds / TIME_STEP)))
        for k in range(1, steps + 1):
            tau = k / steps
            blend = 10 * tau ** 3 - 15 * tau ** 4 + 6 * tau ** 5          # minimum jerk
            self._place(start + (goal - start) * blend)
            self.world.step()
        self.steps += steps

    def _wait(self, seconds: float) -> None:
        steps = max(1, int(round(seconds / TIME_STEP)))
        self.world.step(steps)
        self.steps += steps

    # ----------------------------------------------------------- perception
    def count_out(self) -> int:
        """Cubes the workspace camera sees lying on the collection area (depth + segmentation).

        The camera is mounted over the workspace (as in the seed's setup), not on the robot:
        the held container would hide the landing area from the robot's bracket camera."""
        prm = self.params
        pose, half_depth, half_width, top = self.area
        view = p.computeViewMatrix(list(prm.camera_eye_m), list(prm.camera_target_m), [0, 0, 1],
                                   physicsClientId=self.client)
        projection = p.computeProjectionMatrixFOV(prm.camera_fov_deg, prm.image_width / prm.image_height, 0.05, 6.0,
                                                  physicsClientId=self.client)
        _, _, _, depth, segmentation = p.getCameraImage(prm.image_width, prm.image_height, view, projection,
                                                        renderer=p.ER_TINY_RENDERER, physicsClientId=self.client)
        shape = (prm.image_height, prm.image_width)
        depth, segmentation = np.asarray(depth, float).reshape(shape), np.asarray(segmentation).reshape(shape)
        points = world_points(depth, view, projection)
        seen = 0
        for cube in self.cubes:
            mask = segmentation == cube
            if int(mask.sum()) < prm.min_pixels:
                continue
            centre = np.median(points[mask], axis=0)
            local = pose.inverse().transform_point(centre)
            on_area = abs(local[0]) <= half_depth and abs(local[1]) <= half_width
            if on_area and top - 0.01 <= centre[2] <= top + prm.on_table_m:
                seen += 1
        return seen

    # ------------------------------------------------------------ gymnasium
    def reset(self, *, seed: int | None = None, options=None):
        super().reset(seed=seed)
        p.restoreState(self._base_state, physicsClientId=self.client)
        rng = np.random.default_rng(seed)
        for cube, position in zip(self.cubes, self._cube_slots(rng)):
            p.resetBasePositionAndOrientation(cube, list(position), list(self.held_orientation),
                                              physicsClientId=self.client)
            p.resetBaseVelocity(cube, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        self._place(np.asarray(self.params.centre_m, float))
        self.state, self.moves, self.steps = 0, 0, 0
        self._wait(self.params.settle_s)
        self.steps = 0
        self.out = self.count_out()
        return self.state, self._info()

    def step(self, action):
        if not self.action_space.contains(action):
            raise SkillError(f"ShakeEnv.step: expected an action in 0..{self.action_space.n - 1}, got {action!r}")
        prm = self.params
        speed, target = divmod(int(action), len(STATES))
        start, goal = self.position_of(self.state), self.position_of(target)
        distance = float(np.linalg.norm(goal - start))
        before = self.steps
        if distance == 0.0:
            self._wait(prm.hold_s)
        else:
            self._move(start, goal, max(prm.min_move_s, distance / prm.speeds_m_s[speed]))
        self._wait(prm.dwell_s)
        self.state, self.moves = target, self.moves + 1
        seen = self.count_out()
        new = max(0, seen - self.out)          # a cube on the table stays out: a hidden one is not back in
        self.out = max(self.out, seen)
        seconds = (self.steps - before) * TIME_STEP
        terminated = self.out >= prm.cubes
        truncated = not terminated and self.moves >= prm.max_moves
        return self.state, new / seconds, terminated, truncated, self._info(success=terminated)

    def _info(self, success: bool = False) -> dict:
        return {"success": success, "cubes_out": self.out, "moves": self.moves, "sim_time_s": self.steps * TIME_STEP,
                "state_name": STATE_NAMES[self.state]}

    def render(self):
        camera = self.world.scene.cameras.get("overview") if self.world.scene.cameras else None
        eye, target = (camera.eye, camera.target) if camera else ((1.6, -1.2, 1.6), self.params.centre_m)
        view = p.computeViewMatrix(list(eye), list(target), [0, 0, 1], physicsClientId=self.client)
        projection = p.computeProjectionMatrixFOV(60, 4 / 3, 0.05, 6.0, physicsClientId=self.client)
        _, _, rgb, _, _ = p.getCameraImage(320, 240, view, projection, renderer=p.ER_TINY_RENDERER,
                                           physicsClientId=self.client)
        return np.asarray(rgb, np.uint8).reshape(240, 320, 4)[:, :, :3]

    def close(self):
        self.world.close()


def world_points(depth: np.ndarray, view, projection) -> np.ndarray:
    """Back-project every pixel of a depth image through the inverse view-projection matrix."""
    h, w = depth.shape
    u = (2.0 * (np.arange(w) + 0.5) / w) - 1.0
    v = 1.0 - (2.0 * (np.arange(h) + 0.5) / h)
    uu, vv = np.meshgrid(u, v)
    ndc = np.stack([uu, vv, 2.0 * depth - 1.0, np.ones_like(depth)], axis=-1).reshape(-1, 4)
    matrix = np.asarray(projection).reshape(4, 4).T @ np.asarray(view).reshape(4, 4).T
    world = ndc @ np.linalg.inv(matrix).T
    return (world[:, :3] / world[:, 3:4]).reshape(h, w, 3)


__all__ = ["ShakeEnv", "SPEEDS", "world_points"]
