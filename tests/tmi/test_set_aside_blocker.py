"""Where an item blamed for blocking an approach is set aside (issues 25/26): on the level of the
item it makes room for, not again within the side distance it blocked from. Fulfillment seed 8
(juice_bottle_1 set down 6 cm from its spot, cookie_box_2's approach met it again) and a
generated store (a sponge put back beside the bowl it blocked, eight times) repeated the
relocation until the replan limit. Real KB, simulator and planning scene on ``grocery.yaml``;
the beliefs are told directly."""

from __future__ import annotations

import math

import pytest

from core.geometry import Pose
from knowplan.engine import Engine
from tmi import poses as ps
from tmi.actions.slots import LEVEL_TOL_M, release_points
from tmi.context import HeldState

SHELF, BENEFICIARY, BLOCKER = "display_1", "cookie_box_2", "juice_bottle_1"
KNOWN = ("snack_can_2", "coffee_can_1", "tea_box_1", "snack_can_1")  # level 1, seen; cookie_box_1 moved away


@pytest.fixture(scope="module")
def shelf():
    engine = Engine("grocery")
    kb, world = engine.kb, engine.world
    sizes = {item.id: tuple(item.size) for item in engine.scene.items}
    for n, name in enumerate((BENEFICIARY,) + KNOWN):
        kb.perceive(name, None, world.ground_truth_pose(name), sizes[name], time=10.0 + n)
    picked_at = world.ground_truth_pose(BLOCKER)
    held = HeldState(item=BLOCKER, ee_from_item=Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)),
                     size=sizes[BLOCKER], shape="cylinder", picked_at=picked_at)
    yield engine, held, ps.furniture_of(kb, SHELF)
    engine.close()


def _same_level_sides(engine, held, furniture, points) -> list[float]:
    """How far to the side of the beneficiary each point in front of it on its level lies."""
    b = engine.world.ground_truth_pose(BENEFICIARY).position
    floor = held.picked_at.position[2] - 0.5 * held.size[2]
    b_local = ps.local_xy(furniture, b)
    return [abs(float(ps.local_xy(furniture, p)[1] - b_local[1])) for p in points
            if abs(float(p[2]) - floor) < LEVEL_TOL_M and ps.local_xy(furniture, p)[0] > b_local[0]]


def test_a_blamed_blocker_goes_farther_to_the_side_than_it_stood(shelf):
    engine, held, furniture = shelf
    kb = engine.kb
    b = ps.local_xy(furniture, engine.world.ground_truth_pose(BENEFICIARY).position)
    was = abs(float(ps.local_xy(furniture, held.picked_at.position)[1] - b[1]))
    beyond = was + math.hypot(*held.size[:2])
    # not blamed (no occludes fact): the corridor alone, slots nearer than `beyond` are offered
    free = _same_level_sides(engine, held, furniture,
                             release_points(engine.tmi.ctx, held, furniture, container=False, keep_clear=BENEFICIARY))
    assert any(side < beyond for side in free), free
    kb.tell("occludes", BLOCKER, BENEFICIARY)  # the pick of the beneficiary was BLOCKED_BY it
    try:
        points = release_points(engine.tmi.ctx, held, furniture, container=False, keep_clear=BENEFICIARY)
    finally:
        kb.retract("occludes", BLOCKER, BENEFICIARY)
    assert points, "there is room elsewhere (behind it, the other levels)"
    sides = _same_level_sides(engine, held, furniture, points)
    assert all(side >= beyond for side in sides), (sides, beyond)
