"""Where an occluder is set aside on a shelf of several levels (issues 25/26): not on the level
above the item it makes room for, in the column in front of it (the arm reaching in under that
board meets what stands at its front), and on the level it was picked from before any other
(the robot has just looked there; another level's neighbours may be unknown to the KB).
Real KB, simulator and planning scene on ``grocery.yaml``; the beliefs are told directly."""

from __future__ import annotations

import math

import pytest

from core.geometry import Pose
from knowplan.engine import Engine
from tmi import poses as ps
from tmi.actions.slots import release_points
from tmi.context import HeldState

SHELF, BENEFICIARY, OCCLUDER = "display_1", "cookie_box_2", "cookie_box_1"
KNOWN = ("juice_bottle_1", "snack_can_2", "coffee_can_1", "tea_box_1", "snack_can_1")  # level 1, seen


@pytest.fixture(scope="module")
def set_aside():
    engine = Engine("grocery")
    kb, world = engine.kb, engine.world
    sizes = {item.id: tuple(item.size) for item in engine.scene.items}
    for n, name in enumerate((BENEFICIARY, OCCLUDER) + KNOWN):
        kb.perceive(name, None, world.ground_truth_pose(name), sizes[name], time=10.0 + n)
    picked_at = world.ground_truth_pose(OCCLUDER)
    held = HeldState(item=OCCLUDER, ee_from_item=Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)),
                     size=sizes[OCCLUDER], shape="box", picked_at=picked_at)
    furniture = ps.furniture_of(kb, SHELF)
    points = release_points(engine.tmi.ctx, held, furniture, container=False, keep_clear=BENEFICIARY)
    yield engine, furniture, points, picked_at
    engine.close()


def test_nothing_is_set_aside_above_the_approach_of_the_item_it_makes_room_for(set_aside):
    engine, furniture, points, _ = set_aside
    beneficiary = engine.world.ground_truth_pose(BENEFICIARY).position
    b_floor = beneficiary[2] - 0.09
    b_side = ps.local_xy(furniture, beneficiary)[1]
    above = [p for p in points if p[2] > b_floor + 0.1]
    assert above, "the level above has room (the KB believes it empty)"
    in_column = [p for p in above if abs(ps.local_xy(furniture, p)[1] - b_side) < 0.15]
    assert not in_column, in_column


def test_the_level_it_was_picked_from_comes_first(set_aside):
    _, _, points, picked_at = set_aside
    floor = picked_at.position[2] - 0.09
    same = [math.isclose(float(p[2]), floor, abs_tol=0.05) for p in points]
    assert any(same) and not all(same), same
    assert same == sorted(same, reverse=True), same  # every same-level point before any other
