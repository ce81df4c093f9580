"""The physics of the bag-shaking skill in a ``sim.SimWorld``: the container, its cubes, the
hand that holds it, the motions, and the camera that counts what came out.

``ShakeRig`` builds an open thin-walled box with a handle on its back wall and its cubes in
a world (the Gymnasium env's own, or the Engine's). The container is a dynamic body pulled
along its path by a stiff constraint (what the hand's grip does); the arm follows by
inverse kinematics with its collisions to the container and the cubes switched off (the
fingers close on the handle); the cubes feel only the container, the table and each other,
so whether they slide out is physics. ``count_out`` is perception: a workspace camera
renders depth and a segmentation mask (the project's stand-in for a detector), each cube's
pixels are back-projected, and a cube counts as out when it is seen lying on the
collection area. No cube pose is read from the simulator.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as p

from core.errors import SkillError
from core.geometry import Pose
from core.camera import back_project
from skills.shake_params import STATES, ShakeParams

TIME_STEP = 1.0 / 240.0
HAND_DOWN = tuple(p.getQuaternionFromEuler((math.pi, 0.0, 0.0)))   # approach axis (z) pointing down
CONSTRAINT_FORCE_N = 400.0


def _quat_multiply(a, b):
    return tuple(p.multiplyTransforms([0, 0, 0], a, [0, 0, 0], b)[1])


def _slerp(a, b, t: float):
    a, b = np.asarray(a, float), np.asarray(b, float)
    dot = float(np.dot(a, b))
    if dot < 0:
        b, dot = -b, -dot
    if dot > 0.9995:
        q = a + t * (b - a)
        return tuple(q / np.linalg.norm(q))
    theta = math.acos(dot)
    return tuple((math.sin((1 - t) * theta) * a + math.sin(t * theta) * b) / math.sin(theta))


class ShakeRig:
    """Container, cubes and hand in ``world``; ``start``: the container's pose when built (None:
    held at the centre state, tilted; else e.g. standing upright on the table)."""

    def __init__(self, world, params: ShakeParams, *, start: Pose | None = None, seed: int = 0):
        self.world, self.params, self.client = world, params, world.client
        self.area = self._collection_area()
        self.held_orientation = tuple(p.getQuaternionFromEuler((0.0, math.radians(params.tilt_deg), 0.0)))
        self.start = start or Pose(tuple(params.centre_m), self.held_orientation)
        # the hand holds the handle from above when the container is in its held pose
        inverse_held = p.invertTransform([0, 0, 0], self.held_orientation)[1]
        self.container_from_hand = _quat_multiply(inverse_held, HAND_DOWN)
        self._build(np.random.default_rng(seed))
        self.pose = self.start

    # ------------------------------------------------------------- building
    def _collection_area(self):
        """The furniture under the centre state: (its pose, half depth, half width, top z)."""
        x, y, _ = self.params.centre_m
        for furniture in self.world.scene.furniture:
            pose = Pose.from_xyz_yaw(furniture.pose.x, furniture.pose.y, 0.0, furniture.pose.yaw)
            local = pose.inverse().transform_point((x, y, 0.0))
            depth, width, _ = furniture.size
            if abs(local[0]) <= depth / 2 and abs(local[1]) <= width / 2:
                return pose, depth / 2, width / 2, float(furniture.levels[-1])
        raise SkillError(f"scene {self.world.scene.name}: no furniture under the shaking centre "
                         f"{list(self.params.centre_m)} (ShakeParams.centre_m) to collect the cubes on")

    def _boxes(self):
        prm = self.params
        wx, wy, wz = prm.container_inner_m
        t, length, width = prm.container_wall_m, prm.handle_length_m, prm.handle_width_m
        self.handle_from_container = np.array([-wx / 2 - t - length / 2, 0.0, 0.0])
        return [((0, 0, -wz / 2 - t / 2), (wx + 2 * t, wy + 2 * t, t)),                                # bottom
                ((wx / 2 + t / 2, 0, 0), (t, wy + 2 * t, wz)), ((-wx / 2 - t / 2, 0, 0), (t, wy + 2 * t, wz)),
                ((0, wy / 2 + t / 2, 0), (wx, t, wz)), ((0, -wy / 2 - t / 2, 0), (wx, t, wz)),
                (tuple(self.handle_from_container), (length, width, width))]                         # handle

    def _build(self, rng) -> None:
        prm = self.params
        boxes = self._boxes()
        halves = [[s / 2 for s in size] for _, size in boxes]
        centres = [list(c) for c, _ in boxes]
        collision = p.createCollisionShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=halves,
                                                collisionFramePositions=centres, physicsClientId=self.client)
        visual = p.createVisualShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=halves, visualFramePositions=centres,
                                          rgbaColors=[[0.2, 0.5, 0.8, 1.0]] * len(boxes), physicsClientId=self.client)
        self.container = p.createMultiBody(prm.container_mass_kg, collision, visual, list(self.start.position),
                                           list(self.start.orientation), physicsClientId=self.client)
        p.changeDynamics(self.container, -1, lateralFriction=prm.cube_friction, physicsClientId=self.client)
        self.constraint = None
        half = prm.cube_size_m / 2
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=[half] * 3, physicsClientId=self.client)
        look = p.createVisualShape(p.GEOM_BOX, halfExtents=[half] * 3, rgbaColor=[0.9, 0.7, 0.3, 1],
                                   physicsClientId=self.client)
        self.cubes = []
        for position in self.cube_slots(self.start, rng):
            cube = p.createMultiBody(prm.cube_mass_kg, shape, look, list(position), list(self.start.orientation),
                                     physicsClientId=self.client)
            p.changeDynamics(cube, -1, lateralFriction=prm.cube_friction, physicsClientId=self.client)
            self.cubes.append(cube)
        robot = self.world.robot
        for link in range(-1, p.getNumJoints(robot.body, physicsClientId=self.client)):
            for body in [self.container, *self.cubes]:
                p.setCollisionFilterPair(robot.body, body, link, -1, 0, physicsClientId=self.client)

    def cube_slots(self, pose: Pose, rng) -> list[np.ndarray]:
        """Cube centres in one layer on the container's lowest inner wall in ``pose``, spread
        over the wall, each displaced by up to ``jitter_m`` / 2 (seeded)."""
        prm = self.params
        inner = np.asarray(prm.container_inner_m, float)
        c = prm.cube_size_m
        rotation = pose.matrix()[:3, :3]
        normals = [(axis, sign) for axis in (0, 1, 2) for sign in (-1, 1) if not (axis == 2 and sign == 1)]
        axis, sign = min(normals, key=lambda n: n[1] * rotation[2, n[0]])          # the wall facing down
        across = [a for a in (0, 1, 2) if a != axis]
        grid = [(u, v) for v in np.linspace(-(inner[across[1]] - c) / 2, (inner[across[1]] - c) / 2 - c, 3)
                for u in np.linspace(-(inner[across[0]] - c) / 2, (inner[across[0]] - c) / 2, 2)]
        out = []
        for index in range(prm.cubes):
            u, v = grid[index % len(grid)]
            local = np.zeros(3)
            local[axis] = sign * (inner[axis] / 2 - c / 2 - 0.002 - (index // len(grid)) * c * 1.05)
            local[across[0]], local[across[1]] = u, v
            local[across] += rng.uniform(-prm.jitter_m, prm.jitter_m, 2) * 0.5
            out.append(pose.transform_point(local))
        return out

    def refill(self, rng) -> None:
        """Put the cubes back into the container in its current pose (a new episode)."""
        for cube, position in zip(self.cubes, self.cube_slots(self.pose, rng)):
            p.resetBasePositionAndOrientation(cube, list(position), list(self.pose.orientation),
                                              physicsClientId=self.client)
            p.resetBaseVelocity(cube, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)

    # --------------------------------------------------------------- motion
    def grasp(self) -> None:
        """Close the hand on the handle: from now on the container follows the hand's path."""
        if self.constraint is None:
            self.constraint = p.createConstraint(self.container, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0],
                                                 list(self.pose.position),
                                                 childFrameOrientation=list(self.pose.orientation),
                                                 physicsClientId=self.client)
        self.world.robot.set_gripper(self.params.handle_width_m)
        self.place(self.pose)

    def release(self) -> None:
        """Open the hand: the container stands on its own again."""
        if self.constraint is not None:
            p.removeConstraint(self.constraint, physicsClientId=self.client)
            self.constraint = None
        self.world.robot.set_gripper(self.world.robot.max_opening)

    def place(self, pose: Pose) -> None:
        """Move the grip's target to ``pose`` (the container's) and the arm's hand to the handle."""
        self.pose = pose
        if self.constraint is not None:
            p.changeConstraint(self.constraint, jointChildPivot=list(pose.position),
                               jointChildFrameOrientation=list(pose.orientation), maxForce=CONSTRAINT_FORCE_N,
                               physicsClientId=self.client)
        robot = self.world.robot
        handle = pose.transform_point(self.handle_from_container)
        hand = _quat_multiply(pose.orientation, self.container_from_hand)
        solution = p.calculateInverseKinematics(robot.body, robot.ee_link, list(handle), list(hand),
                                                maxNumIterations=20, physicsClientId=self.client)
        robot.set_arm_configuration(np.asarray(solution[:7]))

    def transfer(self, goal: Pose, seconds: float) -> int:
        """A minimum-jerk path of the container to ``goal`` (position, and orientation by slerp)."""
        start = self.pose
        a, b = np.asarray(start.position, float), np.asarray(goal.position, float)
        steps = max(1, int(round(seconds / TIME_STEP)))
        for k in range(1, steps + 1):
            tau = k / steps
            blend = 10 * tau ** 3 - 15 * tau ** 4 + 6 * tau ** 5
            self.place(Pose(tuple(a + (b - a) * blend), _slerp(start.orientation, goal.orientation, blend)))
            self.world.step()
        return steps

    def wait(self, seconds: float) -> int:
        steps = max(1, int(round(seconds / TIME_STEP)))
        self.world.step(steps)
        return steps

    def position_of(self, state: int) -> np.ndarray:
        axis, steps = STATES[state]
        offset = np.zeros(3)
        if axis != "C":
            offset["XYZ".index(axis)] = steps * self.params.step_m
        return np.asarray(self.params.centre_m, float) + offset

    def held_pose(self, state: int) -> Pose:
        return Pose(tuple(self.position_of(state)), self.held_orientation)

    def move(self, state: int, target: int, speed: int) -> int:
        """One action: from ``state`` to ``target`` at speed index ``speed`` (a hold when they
        are the same), then the dwell; returns the physics steps it took."""
        prm = self.params
        distance = float(np.linalg.norm(self.position_of(target) - self.position_of(state)))
        if distance == 0.0:
            steps = self.wait(prm.hold_s)
        else:
            steps = self.transfer(self.held_pose(target), max(prm.min_move_s, distance / prm.speeds_m_s[speed]))
        return steps + self.wait(prm.dwell_s)

    # ----------------------------------------------------------- perception
    def count_out(self, *, verify: bool = False) -> int:
        """Cubes the workspace camera sees lying on the collection area; ``verify``: look from
        the second viewpoint too (``verify_eye_m``, the held container may hide a cube under
        it from the first) and count a cube seen in either."""
        seen = self.seen_out(self.params.camera_eye_m)
        if verify:
            seen |= self.seen_out(self.params.verify_eye_m)
        return len(seen)

    def seen_out(self, eye) -> set[int]:
        """The cubes one camera at ``eye`` sees lying on the collection area (depth + segmentation).

        The camera is mounted over the workspace (as in the seed's setup), not on the robot:
        the held container would hide the landing area from the robot's bracket camera."""
        prm = self.params
        pose, half_depth, half_width, top = self.area
        view = p.computeViewMatrix(list(eye), list(prm.camera_target_m), [0, 0, 1], physicsClientId=self.client)
        projection = p.computeProjectionMatrixFOV(prm.camera_fov_deg, prm.image_width / prm.image_height, 0.05, 6.0,
                                                  physicsClientId=self.client)
        width, height = prm.image_width, prm.image_height
        _, _, _, depth, segmentation = p.getCameraImage(width, height, view, projection,
                                                        renderer=p.ER_TINY_RENDERER, physicsClientId=self.client)
        shape = (height, width)
        depth, segmentation = np.asarray(depth, float).reshape(shape), np.asarray(segmentation).reshape(shape)
        points = back_project(depth, view, projection)
        seen = set()
        for cube in self.cubes:
            mask = segmentation == cube
            if int(mask.sum()) < prm.min_pixels:
                continue
            centre = np.median(points[mask], axis=0)
            local = pose.inverse().transform_point(centre)
            on_area = abs(local[0]) <= half_depth and abs(local[1]) <= half_width
            if on_area and top - 0.01 <= centre[2] <= top + prm.on_table_m:
                seen.add(cube)
        return seen


