"""Releases that end where they should, on the real simulator, motion planner and KB: the
open hand leaves a can set down at a counter's front edge where it stood, a slot beside a
tall neighbour is passed over for one where the hand fits, a basket release that failed
is tried again at another drop point, and the way home after a give-up does not repeat
the release that failed (the Task Manager on the real KB and planner)."""

from __future__ import annotations

import copy

import numpy as np
import pybullet as p
import pytest

from core.errors import DomainError
from core.geometry import Pose, quaternion_from_rotation
from planners.actions import Cause
from planners.goals import GoalStatus
from planners.manager import TaskManager
from planners.task import TaskPlanner
from sim import FaultConfig
from tests.task.conftest import ScriptedExecutor, Spot, make_kb
from tests.tmi.recovery_world import act, assert_held, kinds, scene, status_of
from tests.tmi.test_release_recovery import COUNTER, furnished, holding_rig
from tmi import poses as ps
from tmi.actions.slots import empty_slots, hand_fits, release_points
from tmi.hand_volume import HandShape, boxes_hit
from tmi.params import TmiParams

BASKET = {"id": "basket_1", "cls": "Basket", "pose": {"x": 1.0, "y": 1.0, "yaw": -1.5707963},
          "size": [0.3, 0.44, 0.55], "levels": [0.5], "board": 0.015}


def at_counter(rig_factory, spec):
    """soda_can_1 picked from the shelf and carried to the counter's front."""
    rig = holding_rig(rig_factory, spec)
    assert rig.tmi.execute(act("MoveBase", "soda_can_1", "counter_1")).success
    return rig


def slots_now(rig, place="counter_1", container=False):
    """The release points the TMI would try now, best first (the KB's beliefs only)."""
    furniture = ps.furniture_of(rig.kb, place)
    return furniture, release_points(rig.tmi.ctx, rig.tmi.memory.held, furniture, container=container,
                                     failed=rig.tmi.memory.release_failures.get(("soda_can_1", place), ()))


def moved_cm(rig, item, before) -> float:
    return 100.0 * float(np.linalg.norm(np.asarray(rig.world.ground_truth_pose(item).position)[:2] - before[:2]))


def hand_to_item_m(rig, item) -> float:
    """The simulator's closest distance between the robot and ``item`` (within 5 cm)."""
    points = p.getClosestPoints(rig.robot.body, rig.world.body_of(item), 0.05, physicsClientId=rig.world.client)
    return min((pt[8] for pt in points), default=0.05)


def test_a_can_set_down_at_the_counters_front_edge_stays_where_the_hand_let_it_go(rig_factory):
    # a short can (7 cm) taken from deep in the shelf: backed out level right after opening,
    # the fingers dragged it 1.3 cm toward the counter's edge; rising off it first, they do not
    short = {"id": "soda_can_1", "cls": "SodaCan", "shape": "cylinder", "size": [0.066, 0.066, 0.07], "mass": 0.3,
             "placement": {"on": "shelf_1", "level": 1, "offset": [-0.05, 0.0]}}
    spec = scene([short])
    spec["furniture"].append(copy.deepcopy(COUNTER))
    rig = at_counter(rig_factory, spec)
    furniture, slots = slots_now(rig)
    # the front-most slot: the can's centre 5 cm inside the front edge (its margin and radius)
    edge_cm = 100.0 * (furniture.front_x - ps.local_xy(furniture, slots[0])[0])
    assert edge_cm == pytest.approx(5.3, abs=0.2)
    let_go = []
    opens = rig.world.open_gripper

    def open_and_note(**options):   # the simulator's own release; then where the can stands
        result = opens(**options)
        let_go.append(np.asarray(rig.world.ground_truth_pose("soda_can_1").position))
        return result

    rig.world.open_gripper = open_and_note
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "counter_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert status_of(outcome, "retreat_replanned") == ["SOLVED"]   # up off the can, then back, around it
    [released] = let_go
    assert moved_cm(rig, "soda_can_1", released) < 1.0          # the way out did not move it
    assert moved_cm(rig, "soda_can_1", slots[0]) < 2.0          # and it stands at its slot
    truth = rig.world.ground_truth_pose("soda_can_1").position
    assert truth[2] == pytest.approx(0.75 + 0.035, abs=0.005)   # upright on the counter
    assert rig.kb.ask("on_physical", "soda_can_1", "counter_1") == [{}]
    assert hand_to_item_m(rig, "soda_can_1") >= 0.05             # the hand ends clear of it
    assert max(abs(rig.robot.arm_configuration() - rig.robot.ready_configuration)) < 0.05


def test_a_slot_beside_a_tall_neighbour_is_passed_over_for_one_where_the_hand_fits(rig_factory):
    # a tall box 2 cm beside the front-most centre slot: the footprint fits, the fingers do not
    tall = {"id": "cereal_box_1", "cls": "CerealBox", "shape": "box", "size": [0.06, 0.06, 0.3], "mass": 0.4,
            "placement": {"on": "counter_1", "level": 0, "offset": [0.17, 0.085]}}
    rig = at_counter(rig_factory, furnished(COUNTER, items=[tall]))
    furniture = ps.furniture_of(rig.kb, "counter_1")
    held = rig.tmi.memory.held
    footprint_first = empty_slots(rig.tmi.ctx, held, furniture)[0]
    fits = hand_fits(rig.tmi.ctx, held, furniture)
    assert not fits(footprint_first)                  # the footprint's best: the hand would hit the box
    _, slots = slots_now(rig)
    assert fits(slots[0]) and not np.allclose(slots[0], footprint_first)
    box_before = np.asarray(rig.world.ground_truth_pose("cereal_box_1").position)
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "counter_1"))
    assert outcome.success, f"{outcome.cause} {outcome.message}"
    assert moved_cm(rig, "soda_can_1", slots[0]) < 1.0
    assert moved_cm(rig, "cereal_box_1", box_before) < 0.5                # the neighbour untouched
    assert rig.world.ground_truth_pose("cereal_box_1").position[2] == pytest.approx(box_before[2], abs=0.005)


def test_a_basket_release_that_failed_at_one_drop_point_succeeds_at_another(rig_factory):
    stop = {"phase": "approach_release", "after_waypoints": 3, "contact": "basket_1"}
    rig = holding_rig(rig_factory, furnished(BASKET), faults=FaultConfig(contact_stop=stop))
    assert rig.tmi.execute(act("MoveBase", "soda_can_1", "basket_1")).success
    _, before = slots_now(rig, "basket_1", container=True)
    first = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "basket_1"))
    assert not first.success and first.cause is Cause.MOTION_FAILED
    assert kinds(first, "execute_approach_release")[-1] == "carry_home"
    assert_held(rig)
    failed = rig.tmi.memory.release_failures[("soda_can_1", "basket_1")]
    assert any(np.allclose(f, before[0]) for f in failed)               # the drop point that failed
    _, after = slots_now(rig, "basket_1", container=True)
    assert not np.allclose(after[0], before[0])                          # the next try takes another
    second = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "basket_1"))
    assert second.success, f"{second.cause} {second.message}"
    assert rig.kb.ask("inside", "soda_can_1", "basket_1") == [{}]
    truth = np.asarray(rig.world.ground_truth_pose("soda_can_1").position)
    assert np.linalg.norm(truth[:2] - before[0][:2]) > 0.03              # not where the first try was
    assert ("soda_can_1", "basket_1") not in rig.tmi.memory.release_failures   # forgotten once it worked


def test_the_way_home_after_a_give_up_does_not_repeat_the_failed_release():
    # every release of the can onto the counter fails with the can still in the hand:
    # the goal gives up after the second; the way home plans that same release again
    fail = {("ReleaseObject", "coffee_can_1"): [(Cause.RELEASE_FAILED, ())] * 12}
    kb = make_kb({"coffee_can_1": "display_1"})
    executor = ScriptedExecutor(kb, {"coffee_can_1": Spot("display_1", 1, 0.0)}, fail=fail)
    manager = TaskManager(kb, executor, planner=TaskPlanner("fulfillment", engine="fast-downward", time_limit=20.0))
    manager.order("CoffeeCan", to="counter_1")
    [report] = manager.run()
    releases = [a for a in executor.log if a.name == "ReleaseObject"]
    assert report.status is GoalStatus.GAVE_UP
    assert [str(a) for a in releases] == ["ReleaseObject(robot_1, coffee_can_1, counter_1)"] * 2
    assert report.reason.endswith("; could not return home: ReleaseObject(robot_1, coffee_can_1, counter_1) "
                                  "failed already")
    assert kb.ask("grasped_by", "coffee_can_1", "H") == [{"H": "hand_1"}]    # still held: not let go anywhere


def test_the_open_hands_points_hit_a_tall_box_by_the_fingers_or_the_palm_and_no_other():
    hand = HandShape(opening=0.08, finger_depth=0.045, finger_half_width=0.01, half_width=0.105, length=0.065,
                        half_thickness=0.035)
    # the tips at (0, 0, 1), approaching along world -x, the fingers across world y: the
    # fingers at y = +-0.05 over x 0 .. 0.045, the hand body over x 0.045 .. 0.11, |y| <= 0.105
    toward_minus_x = np.column_stack([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    points = hand.points(Pose((0.0, 0.0, 1.0), quaternion_from_rotation(toward_minus_x)))
    by_tips = (Pose.from_xyz_yaw(-0.02, 0.075, 1.0, 0.0), (0.06, 0.06, 0.3))   # where a finger opens
    ahead = (Pose.from_xyz_yaw(-0.06, 0.0, 1.0, 0.0), (0.04, 0.04, 0.3))      # beyond the fingertips
    by_palm = (Pose.from_xyz_yaw(0.09, 0.09, 1.0, 0.0), (0.04, 0.04, 0.3))    # where the hand body is
    short = (Pose.from_xyz_yaw(0.02, 0.08, 0.85, 0.0), (0.06, 0.06, 0.1))     # below the hand
    assert boxes_hit(points, [by_tips, ahead, by_palm, short]) == [0, 2]
    assert boxes_hit(points, [ahead], margin=0.05) == [0]                   # grown to the fingertips


def test_the_release_tolerance_must_be_above_zero():
    assert TmiParams().release_tolerance_m == 0.03
    with pytest.raises(DomainError, match="release_tolerance_m: expected a number > 0, got 0"):
        TmiParams.from_mapping({"release_tolerance_m": 0})
