"""Small PyBullet scenes for the motion planners: a fixed Panda, a shelf board, a wall.

Each module gets its own DIRECT client so tests cannot disturb one another's world.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p
import pybullet_data
import pytest

from core.geometry import Pose
from motion import CollisionChecker, InverseKinematics, joint_limits

READY_Q = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
ARM_JOINTS = list(range(7))
GRASP_LINK = 11  # panda_grasptarget
DOWN = (1.0, 0.0, 0.0, 0.0)  # gripper z axis pointing down


@dataclass
class PandaScene:
    client: int
    robot: int
    shelf: int
    wall: int
    limits: tuple[np.ndarray, np.ndarray]
    ready_q = READY_Q
    joints = ARM_JOINTS
    grasp_link = GRASP_LINK
    down = DOWN

    @property
    def obstacles(self) -> list[int]:
        return [self.shelf, self.wall]

    def checker(self, **kwargs) -> CollisionChecker:
        kwargs.setdefault("obstacles", self.obstacles)
        return CollisionChecker(self.client, self.robot, ARM_JOINTS, **kwargs)

    def ik(self, checker=None) -> InverseKinematics:
        return InverseKinematics(self.client, self.robot, ARM_JOINTS, GRASP_LINK, self.limits, ready_q=READY_Q, checker=checker)

    def box(self, position, half_extents, mass=0.0) -> int:
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half_extents, physicsClientId=self.client)
        return p.createMultiBody(mass, shape, basePosition=position, physicsClientId=self.client)


def build_panda_scene() -> PandaScene:
    """Panda at the origin; a shelf board 0.3 m high in front; a wall splitting left from right above it."""
    client = p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
    robot = p.loadURDF("franka_panda/panda.urdf", useFixedBase=True, physicsClientId=client)
    scene = PandaScene(client, robot, -1, -1, joint_limits(client, robot, ARM_JOINTS))
    scene.shelf = scene.box((0.55, 0.0, 0.3), (0.15, 0.4, 0.01))
    scene.wall = scene.box((0.5, 0.0, 0.55), (0.1, 0.02, 0.25))
    p.resetJointStatesMultiDof(robot, ARM_JOINTS, [[v] for v in READY_Q], physicsClientId=client)
    return scene


@pytest.fixture(scope="module")
def scene():
    built = build_panda_scene()
    yield built
    p.disconnect(built.client)


@pytest.fixture(scope="session")
def side_pose():
    """``side_pose(centre, back)``: a horizontal side grasp of an item at ``centre`` on a
    display of yaw 0 (gripper z along world -x), ``back`` metres out from it."""
    from core.geometry import Pose

    def pose(centre, back):
        rotation = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
        matrix = np.eye(4)
        matrix[:3, :3], matrix[:3, 3] = rotation, np.asarray(centre) + np.array([back, 0.0, 0.0])
        return Pose.from_matrix(matrix)
    return pose


def side_grasp(world, item_id: str, shelf: str, back: float = 0.10) -> tuple[Pose, Pose]:
    """(pregrasp, grasp) of an item on ``shelf`` from its ground-truth pose: gripper z into
    the shelf (its -x), fingers across; the pregrasp ``back`` m out."""
    yaw = world.scene.furniture_by_id(shelf).pose.yaw
    approach = np.array([-np.cos(yaw), -np.sin(yaw), 0.0])
    closing = np.array([-np.sin(yaw), np.cos(yaw), 0.0])
    grasp = np.eye(4)
    grasp[:3, :3] = np.column_stack([np.cross(closing, approach), closing, approach])
    grasp[:3, 3] = world.ground_truth_pose(item_id).position
    pregrasp = grasp.copy()
    pregrasp[:3, 3] -= back * approach
    return Pose.from_matrix(pregrasp), Pose.from_matrix(grasp)


def park_in_front(world, shelf: str, gap: float = 0.5) -> None:
    """The mobile base ``gap`` m in front of ``shelf`` facing it, the arm at ready."""
    furniture = world.scene.furniture_by_id(shelf)
    x, y, _ = furniture.world_from_furniture().transform_point((furniture.size[0] / 2 + gap, 0.0, 0.0))
    world.robot.set_base_pose(x, y, furniture.pose.yaw + np.pi)
    world.robot.set_arm_configuration(world.robot.ready_configuration)


def fine_states(path, step_rad=0.005):
    """Every state of ``path``'s straight edges at most ``step_rad`` apart in every joint."""
    for a, b in zip(path, path[1:]):
        a, b = np.asarray(a, float), np.asarray(b, float)
        count = max(1, int(math.ceil(np.max(np.abs(b - a)) / step_rad)))
        for k in range(count + 1):
            yield a + (b - a) * (k / count)


def fine_check(checker, path, step_rad=0.005) -> list[np.ndarray]:
    """The independent judge: the states of ``path`` (0.005 rad apart) the checker finds colliding."""
    with checker.preserved_state():
        return [q for q in fine_states(path, step_rad) if not checker.is_valid(q)]


def item_checkers(world, item_id: str):
    """(ik, full, near) for ``item_id``: ``full`` checks every obstacle, ``near`` all but the
    item, and ``ik`` (seeded at ready) keeps ``full`` free."""
    robot = world.robot
    obstacles = world.obstacle_bodies()
    full = CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=obstacles)
    near = CollisionChecker(world.client, robot.body, robot.arm_joints,
                            obstacles=[b for b in obstacles if b != world.body_of(item_id)])
    ik = InverseKinematics(world.client, robot.body, robot.arm_joints, robot.ee_link, robot.arm_limits(),
                           ready_q=robot.ready_configuration, checker=full)
    return ik, full, near


def approach_queries(world, item_id: str, shelf: str):
    """(full, near, ready, pregrasp, grasp) for ``item_id`` on ``shelf``, the robot parked in
    front (``item_checkers``); the IK pair is seeded (ready, then 20 random seeds) and the arm
    is left at ready."""
    robot = world.robot
    park_in_front(world, shelf)
    ik, full, near = item_checkers(world, item_id)
    pre_pose, grasp_pose = side_grasp(world, item_id, shelf)
    ready = np.asarray(robot.ready_configuration, float)
    with full.preserved_state(), near.preserved_state():
        rng = np.random.default_rng(0)
        seeds = [ready, *[rng.uniform(*robot.arm_limits()) for _ in range(20)]]
        pair = ik.solve_approach(pre_pose, grasp_pose, seeds=seeds, second_checker=near)
    assert pair is not None, f"test set-up: no IK pair for {item_id}"
    robot.set_arm_configuration(ready)
    return full, near, ready, pair[0], pair[1]
