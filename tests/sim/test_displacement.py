"""The generated benchmark's displacement figures: what moved besides the goal item, and how
far the goal item ended from its release slot, on a real world and KB."""

import pybullet as p

from core.geometry import Pose
from evaluation import displacement
from kb.knowledge_base import KnowledgeBase
from sim.scene import load_scene
from sim.world import SimWorld


def shift(world, name: str, dx: float) -> None:
    pose = world.ground_truth_pose(name)
    p.resetBasePositionAndOrientation(world.body_of(name), (pose.position[0] + dx, *pose.position[1:]),
                                      pose.orientation, physicsClientId=world.client)


def test_an_item_pushed_aside_is_counted_and_the_goal_item_is_not():
    world = SimWorld(load_scene("grocery"))
    try:
        before = displacement.item_positions(world)
        goal, other = world.item_ids()[:2]
        shift(world, goal, 0.03)
        shift(world, other, 0.02)
        moved = sorted(displacement.displaced_mm(before, displacement.item_positions(world), goal))
        assert len(moved) == len(before) - 1
        assert abs(moved[-1] - 20.0) < 0.5 and moved[-2] < 0.5  # the other item, and nothing else
    finally:
        world.close()


def test_the_goal_offset_is_horizontal_from_the_last_release_that_told_a_pose():
    world = SimWorld(load_scene("grocery"))
    kb = KnowledgeBase()
    try:
        item = world.item_ids()[0]
        ended = world.ground_truth_pose(item)
        kb.add_item(item, world.class_of(item), size=world.size_of(item))
        kb.add_robot("robot_1", hand="hand_1")
        assert displacement.goal_offset_mm(world, kb, item) is None  # never released
        kb.grasped(item, "hand_1", 1.0)
        slot = Pose((ended.position[0] + 0.012, ended.position[1], ended.position[2] + 0.05), ended.orientation)
        kb.released(item, "hand_1", 2.0, pose=slot)
        assert abs(displacement.goal_offset_mm(world, kb, item) - 12.0) < 0.5
        assert displacement.summary([1.0, 3.0], [12.0, None]) == {"others_p95": 2.9, "others_max": 3.0,
                                                                    "goal_p95": 12.0, "goal_max": 12.0}
    finally:
        world.close()


def test_collateral_leaves_out_the_items_the_robot_picked():
    # two items moved: one the hand held (set aside on purpose), one only pushed (collateral)
    world = SimWorld(load_scene("grocery"))
    kb = KnowledgeBase()
    try:
        goal, aside, pushed = world.item_ids()[:3]
        before = displacement.item_positions(world)
        for name in (goal, aside, pushed):
            kb.add_item(name, world.class_of(name), size=world.size_of(name))
        kb.add_robot("robot_1", hand="hand_1")
        kb.grasped(aside, "hand_1", 1.0)
        kb.released(aside, "hand_1", 2.0, pose=world.ground_truth_pose(aside))
        shift(world, aside, 0.25)
        shift(world, pushed, 0.04)
        after = displacement.item_positions(world)
        picked = displacement.picked_items(kb, before)
        assert picked == {aside}                                   # never the pushed one, nor the unknown ids
        others = sorted(displacement.displaced_mm(before, after, goal))
        collateral = sorted(displacement.collateral_mm(before, after, goal, picked))
        assert abs(others[-1] - 250.0) < 0.5 and abs(others[-2] - 40.0) < 0.5
        assert len(collateral) == len(others) - 1 and abs(collateral[-1] - 40.0) < 0.5
        figures = displacement.summary(others, [None], collateral)
        assert figures["others_max"] == 250.0 and figures["collateral_max"] == 40.0
        assert set(figures) == {"others_p95", "others_max", "goal_p95", "goal_max", "collateral_p95", "collateral_max"}
    finally:
        world.close()
