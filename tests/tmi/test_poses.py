"""Base, viewpoint and release poses from the KB's furniture and item beliefs."""

import math

import numpy as np
import pytest

from core.geometry import Pose
from kb.knowledge_base import KnowledgeBase
from tmi import poses as ps


@pytest.fixture
def kb():
    kb = KnowledgeBase(loader="rdflib")
    # a shelf whose front faces +y (yaw 90 degrees), 2 m from the origin
    kb.add_furniture("shelf_1", "Shelf", pose=Pose.from_xyz_yaw(0.0, 2.0, 0.0, math.pi / 2), size=(0.4, 0.8, 1.2),
                     levels=[0.3, 0.8])
    kb.add_item("soda_can_1", "SodaCan", size=(0.066, 0.066, 0.12), believed_at="shelf_1")
    kb.perceive("soda_can_1", "SodaCan", Pose.from_xyz_yaw(0.2, 2.1, 0.86), (0.066, 0.066, 0.12), 1.0, 1.0)
    yield kb
    kb.close()


MODEL = ps.BasePoseModel(reach=0.55, arm_offset=(0.12, 0.0), robot_radius=0.36)


def test_base_pose_faces_the_front_at_reach_in_line_with_the_item(kb):
    base = ps.base_pose_for_target(kb, "soda_can_1", MODEL)
    assert base.yaw == pytest.approx(-math.pi / 2)  # looking along the shelf's -x (world -y)
    assert base.position[0] == pytest.approx(0.2)  # in line with the item
    # shoulder (0.12 ahead of the base) at the preferred reach from the item
    shoulder_y = base.position[1] - 0.12
    assert shoulder_y - 2.1 == pytest.approx(0.55)
    assert base.position[1] - 2.0 >= 0.2 + MODEL.robot_radius  # clear of the front


def test_a_deep_item_is_reached_with_the_arm_stretched_from_farther_back(kb):
    """A back-row item 0.3 m inside the front: the shoulder stands ``deep_stretch`` of the
    depth beyond ``shallow_depth`` farther than ``reach`` (the forearm flat under the board)."""
    kb.add_item("soda_can_2", "SodaCan", size=(0.066, 0.066, 0.12), believed_at="shelf_1")
    kb.perceive("soda_can_2", "SodaCan", Pose.from_xyz_yaw(0.2, 1.9, 0.86), (0.066, 0.066, 0.12), 1.0, 1.0)
    base = ps.base_pose_for_target(kb, "soda_can_2", MODEL)
    shoulder_y = base.position[1] - 0.12
    extra = MODEL.deep_stretch * (0.3 - MODEL.shallow_depth)
    assert extra > 0.1
    assert shoulder_y - 1.9 == pytest.approx(MODEL.reach + extra)


def test_furniture_target_is_served_from_the_middle_of_its_front(kb):
    base = ps.base_pose_for_target(kb, "shelf_1", MODEL)
    assert base.position[0] == pytest.approx(0.0)
    assert base.position[1] > 2.2


def test_unperceived_item_uses_where_it_is_stocked(kb):
    kb.add_item("soda_can_2", "SodaCan", size=(0.066, 0.066, 0.12), believed_at="shelf_1")
    base = ps.base_pose_for_target(kb, "soda_can_2", MODEL)
    assert base.position[0] == pytest.approx(0.0) and base.yaw == pytest.approx(-math.pi / 2)


def test_viewpoints_differ_on_each_retry(kb):
    furniture = ps.furniture_of(kb, "shelf_1")
    views = [ps.viewpoint(furniture, (0.0, 2.0, 0.8), k, MODEL) for k in range(4)]
    xy = {tuple(np.round(v.position[:2], 3)) for v in views}
    assert len(xy) == 4
    assert views[1].position[0] * views[2].position[0] < 0  # one to each side
    assert all(v.position[1] >= views[0].position[1] - 1e-9 for v in views)  # never closer


def test_slots_are_ranked_front_first_on_the_wanted_level(kb):
    furniture = ps.furniture_of(kb, "shelf_1")
    slots = [a["P"] for a in kb.ask("empty_slot", "shelf_1", [0.08, 0.08, 0.12], "P")]
    assert slots, "the shelf has room"
    ranked = ps.choose_slot(furniture, slots, level_z=0.8, prefer_xy=(0.0, 2.6))
    assert ranked[0][2] == pytest.approx(0.8)
    depth = [furniture.front_x - ps.local_xy(furniture, p)[0] for p in ranked]
    assert depth[0] == pytest.approx(min(depth))
    # no slot overlaps the believed can (empty_slot/3 keeps the clearance)
    for p in ranked:
        assert max(abs(p[0] - 0.2), abs(p[1] - 2.1)) > 0.066 / 2 + 0.04 - 1e-6 or abs(p[2] - 0.8) > 0.1
