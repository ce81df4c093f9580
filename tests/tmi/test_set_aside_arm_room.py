"""The room the arm needs (issues 25/26): a pick blocked by a movable object remembers where
the arm's links were in the IK solutions that object spoiled, and a set-aside made for that
item keeps out of it. Fulfillment seed 36 set a juice bottle aside twice beside the snack
can it blocked, each time still where the wrist swings on the deep reach, until the order
was given up. Real simulator, KB and IK on a fixed Panda and one bench (``bench_world``)."""

from __future__ import annotations

import numpy as np

from planners.actions import Cause
from tmi.actions.arm_room import outside_room
from tmi.actions.slots import release_points
from tmi.context import HeldState
from tmi import poses as ps
from core.geometry import Pose

from tests.tmi.bench_world import BENCH_TOP_M, item, pick, scene

CAN, BOX = (0.066, 0.066, 0.12), (0.06, 0.06, 0.20)


def _in_room(point, size, room) -> bool:
    return not outside_room([np.asarray(point, float)], size, room)


def test_outside_room_keeps_the_slots_whose_column_misses_every_box():
    room = [(0.40, -0.05, 0.70, 0.50, 0.05, 0.90)]
    slots = [np.array([0.45, 0.0, 0.72]), np.array([0.45, 0.30, 0.72]), np.array([0.45, 0.0, 0.95])]
    kept = outside_room(slots, (0.06, 0.06, 0.1), room)
    assert [tuple(p) for p in kept] == [(0.45, 0.30, 0.72), (0.45, 0.0, 0.95)]  # beside it, above it
    assert len(outside_room(slots, (0.06, 0.06, 0.1), [])) == 3                 # no room known: all


def test_a_blocked_pick_remembers_the_arm_room_and_a_set_aside_keeps_out_of_it(rig_factory):
    # a tall box right in front of the can: every pregrasp of the can's approaches meets it
    rig = rig_factory(scene([item("soda_can_7", "SodaCan", CAN, 0.72, 0.0, shape="cylinder"),
                             item("tea_box_7", "TeaBox", BOX, 0.55, 0.0)]))
    for name in ("soda_can_7", "tea_box_7"):
        rig.tell_true_pose(name)
    outcome = rig.tmi.execute(pick("soda_can_7"))
    assert not outcome.success and outcome.cause is Cause.BLOCKED_BY, outcome.message
    assert "tea_box_7" in outcome.objects
    memory, ctx = rig.tmi.memory, rig.tmi.ctx
    room = memory.arm_room.get("soda_can_7")
    assert room, "a blocked pick leaves the links' boxes of the solutions the box spoiled"
    box_spot = rig.world.ground_truth_pose("tea_box_7").position
    assert _in_room((box_spot[0], box_spot[1], BENCH_TOP_M), BOX, room)  # where it stood is in the room

    # setting the box aside for the can: no offered slot lies in the room; without the room
    # the corridor alone offers slots that do
    furniture = ps.furniture_of(ctx.kb.kb, "bench_a")
    held = HeldState(item="tea_box_7", ee_from_item=Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)),
                     size=BOX, shape="box", picked_at=rig.world.ground_truth_pose("tea_box_7"))
    rig.world.remove_object("tea_box_7")  # in the hand now: the bench around it is free
    ctx.kb.forget_pose("tea_box_7", 100.0)
    without = release_points(ctx, held, furniture, container=False, keep_clear="soda_can_7")
    assert any(_in_room(p, BOX, room) for p in without), "the corridor alone lets the box back into the room"
    with_room = release_points(ctx, held, furniture, container=False, keep_clear="soda_can_7", arm_room=room)
    assert with_room and not any(_in_room(p, BOX, room) for p in with_room)

    # the pick that works forgets the room
    planned = rig.tmi.execute(pick("soda_can_7"))
    assert planned.success, planned.message
    assert "soda_can_7" not in memory.arm_room
