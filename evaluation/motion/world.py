"""The world of the arm-motion benchmarks and tests: grocery.yaml in PyBullet, the base parked at the display.

Everything about the world is read from the scene: the shelf is the furniture with the
``display`` role, its front row the items with the largest front offset on each board, its
back row the items standing behind a front item on the same board. Used by
``benchmarks/arm_motion.py``, ``benchmarks/collision_model.py`` and the motion tests.
"""

from __future__ import annotations

import math

import numpy as np

from core.geometry import Pose

SCENE = "grocery"
PREGRASP_BACK = 0.10
BASE_CLEARANCE = 0.25  # chassis front to shelf front: the shoulder then sits ~0.55 m from the front row
CHASSIS_HALF_DEPTH = 0.25


class World:
    """What the benchmark needs of a world: scene, robot, client, bodies by name, true poses."""

    def __init__(self, scene: str = SCENE):
        import sim

        self.scene = sim.load_scene(scene)
        self._sim = sim.SimWorld(self.scene)
        self.client, self.robot = self._sim.client, self._sim.robot
        names = [f.id for f in self.scene.furniture] + [i.id for i in self.scene.items]
        self.bodies = {name: self._sim.body_of(name) for name in names}

    def true_pose(self, item_id: str) -> Pose:
        """Ground truth of an item (benchmarks may use it; the planner stack never does)."""
        return self._sim.ground_truth_pose(item_id)

    def close(self) -> None:
        self._sim.close()


def display_shelf(scene):
    """The first furniture with the ``display`` role (declared, or its class's default)."""
    from sim.scene.classes import scene_roles

    return scene.furniture_by_id(scene_roles(scene, required=("display",))["display"][0])


def park_in_front(scene, robot) -> None:
    """Base facing the display, its chassis BASE_CLEARANCE in front of the shelf's front face."""
    shelf = display_shelf(scene)
    frame = shelf.world_from_furniture()
    distance = shelf.size[0] / 2 + CHASSIS_HALF_DEPTH + BASE_CLEARANCE
    x, y, _ = frame.transform_point((distance, 0.0, 0.0))
    robot.set_base_pose(x, y, shelf.pose.yaw + math.pi)


def ready_in_front(world) -> np.ndarray:
    """The benchmark's starting state: ``world``'s robot parked in front of the display, its
    arm at the ready configuration, which is returned."""
    robot = world.robot
    park_in_front(world.scene, robot)
    robot.set_arm_configuration(robot.ready_configuration)
    return np.asarray(robot.ready_configuration, float)


def side_grasp(scene, item, centre: Pose) -> tuple[Pose, Pose]:
    """(pregrasp, grasp) poses of the grasp centre at ``centre``: gripper z along the shelf's -x, fingers across y."""
    shelf = scene.furniture_by_id(item.placement.on)
    yaw = shelf.pose.yaw
    approach = np.array([-math.cos(yaw), -math.sin(yaw), 0.0])  # into the shelf
    closing = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
    rotation = np.column_stack([np.cross(closing, approach), closing, approach])
    grasp = np.eye(4)
    grasp[:3, :3], grasp[:3, 3] = rotation, centre.position
    pregrasp = grasp.copy()
    pregrasp[:3, 3] -= PREGRASP_BACK * approach
    return Pose.from_matrix(pregrasp), Pose.from_matrix(grasp)


def front_items(scene):
    """Front-row items of the display: the largest front offset (local x) among its items."""
    items = scene.items_on(display_shelf(scene).id)
    front_x = max(i.placement.offset[0] for i in items)
    return [i for i in items if abs(i.placement.offset[0] - front_x) < 1e-9]


def _behind(back, front) -> bool:
    """``back`` stands behind ``front`` on the same board: farther in, footprints overlapping across."""
    if back.placement.level != front.placement.level or back.placement.offset[0] >= front.placement.offset[0]:
        return False
    half_widths = (back.size[1] + front.size[1]) / 2
    return abs(back.placement.offset[1] - front.placement.offset[1]) < half_widths


def back_items(scene) -> list[tuple]:
    """(back-row item, the front item it stands behind) pairs of the display."""
    fronts = front_items(scene)
    pairs = []
    for item in scene.items_on(display_shelf(scene).id):
        occluders = [f for f in fronts if f.id != item.id and _behind(item, f)]
        if occluders:
            pairs.append((item, occluders[0]))
    return pairs
