"""Grasps robust to perception error (paper IV.D.2: "If the pose of an object was noisy so
the robot could not grasp the object, the robot tried again after updating the pose").

Real simulator, perception, KB, OMPL; the ground truth is read only by the assertions.
"""

from __future__ import annotations

import math

import numpy as np

import knowplan
from core.geometry import Pose
from planners.actions import Action
from sim import load_scene
from sim.faults import FaultConfig
from tmi import poses as ps
from tmi.actions.looking import look_closely
from tmi.actions.move_base import base_goal
from tmi.actions.release import prerelease_distance
from tmi.context import ActionRun, HeldState


def _run(rig, item: str) -> ActionRun:
    action = Action("PickObject", ("robot_1", item, "display_1"))
    return ActionRun(action, index=0, seed=0, params=rig.tmi.params)


def _find_and_approach(rig, item: str) -> None:
    for action in (Action("MoveBase", ("robot_1", "counter_1", "display_1")),
                   Action("FindObj", ("robot_1", item, "display_1")),
                   Action("MoveBase", ("robot_1", "display_1", item))):
        outcome = rig.tmi.execute(action)
        assert outcome.success, outcome.message


def test_an_item_under_a_shelf_board_is_believed_at_its_height(rig_factory):
    # on the display's lowest board (moved there: the shipped scene keeps that board's
    # back row empty) the board of level 1 hides the top of the juice bottle from the
    # display's front: the half-seen cuboid is completed upward (it was believed 15 cm too low)
    data = load_scene("grocery").model_dump()
    juice = next(item for item in data["items"] if item["id"] == "juice_bottle_1")
    juice["placement"].update(level=0, offset=[0.09, -0.18])
    rig = rig_factory(data)
    outcome = rig.tmi.execute(Action("MoveBase", ("robot_1", "counter_1", "display_1")))
    assert outcome.success
    assert rig.tmi.execute(Action("FindObj", ("robot_1", "juice_bottle_1", "display_1"))).success
    believed = np.asarray(rig.kb.pose_of("juice_bottle_1").position)
    truth = np.asarray(rig.world.ground_truth_pose("juice_bottle_1").position)
    assert abs(believed[2] - truth[2]) < 0.01, (believed, truth)


def test_a_box_seen_at_its_corner_gets_its_yaw_and_centre(rig_factory):
    # from the close base pose the camera sees the front and a side of the cereal box; the
    # minimum-area rectangle of those two faces is ambiguous (the hypotenuse), the edges are not
    rig = rig_factory(load_scene("grocery"))
    _find_and_approach(rig, "cereal_box_1")
    assert look_closely(rig.tmi.ctx, "cereal_box_1", _run(rig, "cereal_box_1"))
    believed = rig.kb.pose_of("cereal_box_1")
    truth = rig.world.ground_truth_pose("cereal_box_1")
    yaw_error = (believed.yaw - truth.yaw + math.pi / 2) % math.pi - math.pi / 2
    assert abs(yaw_error) < math.radians(3), math.degrees(yaw_error)
    assert np.linalg.norm(np.subtract(believed.position, truth.position)[:2]) < 0.01


def test_the_close_look_fuses_frames_against_pose_noise(rig_factory):
    # 1 cm noise per detection; the look right before the grasp fuses eight frames
    rig = rig_factory(load_scene("grocery"), seed=3, faults=FaultConfig(pose_noise_m=0.01, seed=3))
    _find_and_approach(rig, "juice_bottle_1")
    truth = np.asarray(rig.world.ground_truth_pose("juice_bottle_1").position)
    errors = []
    for _ in range(4):
        assert look_closely(rig.tmi.ctx, "juice_bottle_1", _run(rig, "juice_bottle_1"))
        errors.append(np.linalg.norm(np.asarray(rig.kb.pose_of("juice_bottle_1").position)[:2] - truth[:2]))
    assert max(errors) < 0.012, errors
    assert np.mean(errors) < 0.008, errors


def test_the_prerelease_keeps_a_large_box_outside_the_shelf(rig_factory):
    rig = rig_factory(load_scene("grocery"))
    ctx = rig.tmi.ctx
    held = HeldState("cereal_box_1", rig.world.ground_truth_pose("cereal_box_1"), (0.16, 0.065, 0.24))
    shelf = ps.furniture_of(rig.kb, "display_1")
    slot = ps._world_xy(shelf, (shelf.front_x - 0.12, 0.2))
    goal = Pose.from_xyz_yaw(float(slot[0]), float(slot[1]), shelf.levels[1] + 0.13, 0.0)
    gad = -ps.front_normal(shelf)
    gad = np.array([gad[0], gad[1], 0.0])
    back = prerelease_distance(ctx, held, shelf, goal, gad)
    # the whole footprint (half diagonal) behind the front face at the prerelease
    deepest = 0.12 + 0.5 * math.hypot(0.16, 0.065)
    assert back >= deepest, (back, deepest)
    # on the counter's open top the short prerelease stays
    counter = ps.furniture_of(rig.kb, "counter_1")
    top = Pose.from_xyz_yaw(*ps._world_xy(counter, (counter.front_x - 0.12, 0.0)), counter.levels[-1] + 0.13, 0.0)
    gad_c = -ps.front_normal(counter)
    short = prerelease_distance(ctx, held, counter, top, np.array([gad_c[0], gad_c[1], 0.0]))
    assert short == ctx.params.prerelease_min_m


def test_an_order_with_pose_noise_slip_and_base_slip_is_delivered():
    # seed 0: the pick after the close look leaves the arm a hair beyond a joint limit; the
    # release plans from the clipped configuration (every try was START_IN_COLLISION)
    report = knowplan.plan_and_execute("(on juice_bottle_1 counter_1)", scene="grocery", seed=0,
                                       faults={"pose_noise_m": 0.01, "grasp_slip_probability": 0.1,
                                               "base_slip_max_m": 0.05})
    steps = [(a.name, a.cause) for a in report.actions]
    assert report.success, steps
    assert not [s for s in steps if s[1] is not None], steps


def test_after_a_failed_pick_the_base_pose_for_the_item_changes(rig_factory):
    # "the robot tried again after updating the pose or changing its base pose" (IV.D.2)
    rig = rig_factory(load_scene("grocery"))
    rig.tell_true_pose("cereal_box_2")
    ctx, memory = rig.tmi.ctx, rig.tmi.memory
    first = base_goal(ctx, memory, "cereal_box_2")
    seen = [tuple(np.round(first.position[:2], 3))]
    for failures in range(1, 4):
        memory.pick_failures["cereal_box_2"] = failures
        goal = base_goal(ctx, memory, "cereal_box_2")
        assert abs(goal.yaw - first.yaw) < 1e-9
        seen.append(tuple(np.round(goal.position[:2], 3)))
    assert len(set(seen)) == len(seen), seen            # each retry from another base pose
    assert max(np.linalg.norm(np.subtract(s, seen[0])) for s in seen) <= 0.13
    memory.pick_failures.clear()                         # a successful pick resets the shifts
    assert np.allclose(base_goal(ctx, memory, "cereal_box_2").position, first.position)
