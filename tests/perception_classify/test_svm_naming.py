"""How the "svm" detector names what it sees: not the furniture of the robot's map (a shelf's
side panel is not an item); among unseen instances of the class first the one believed on
the furniture the segment is on, then one believed nowhere, never one believed elsewhere;
not a segment where an item of another class was seen."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from knowplan.engine import Engine

GROCERY = Path(__file__).parents[2] / "domains" / "scenes" / "grocery.yaml"
CAMERA_Y_OFFSET = -0.21     # the head mast sits at base-frame y = -0.21 (tests/sim/test_perception.py)


def grocery_believing(tmp_path: Path, beliefs: dict[str, str]) -> Path:
    """The grocery scene with ``beliefs`` (item -> furniture id or "null") as its believed_at."""
    text = GROCERY.read_text()
    for item, place in beliefs.items():
        text, count = re.subn(r"(\{id: %s,.*?\}\})" % re.escape(item),
                              lambda match: match.group(1)[:-1] + f", believed_at: {place}}}", text, count=1,
                              flags=re.S)
        assert count == 1, item
    path = tmp_path / "grocery_beliefs.yaml"
    path.write_text(text.replace("name: grocery", "name: grocery_beliefs", 1))
    return path


def seen_at_the_display(engine: Engine, item: str) -> dict:
    """The svm detections, by id, with the head camera in line with ``item`` on display_1."""
    world = engine.world
    target = world.ground_truth_pose(item).position
    world.robot.set_base_pose(1.1, target[1] + CAMERA_Y_OFFSET, math.pi)
    return {d.id: d for d in engine.perception.perceive(target)}


def test_an_unseen_item_believed_nowhere_is_named_where_it_is_seen(tmp_path):
    # juice_bottle_1 is the only JuiceBottle; it stands on the display
    with Engine(grocery_believing(tmp_path, {"juice_bottle_1": "null"}), detector="svm") as engine:
        detections = seen_at_the_display(engine, "juice_bottle_1")
        assert "juice_bottle_1" in detections and detections["juice_bottle_1"].cls == "JuiceBottle"


def test_an_item_believed_elsewhere_is_not_named_even_after_it_was_not_found_there(tmp_path):
    # a misclassified segment must not take the name of an item believed elsewhere (the
    # belief is the guard; the oracle finds such an item, this detector does not)
    with Engine(grocery_believing(tmp_path, {"juice_bottle_1": "storage_1"}), detector="svm") as engine:
        assert "juice_bottle_1" not in seen_at_the_display(engine, "juice_bottle_1")
        engine.kb.tell("not_found", "juice_bottle_1", "storage_1")     # what a failed FindObj tells
        assert "juice_bottle_1" not in seen_at_the_display(engine, "juice_bottle_1")


def test_of_two_unseen_instances_the_one_believed_on_this_furniture_is_named_first(tmp_path):
    # coffee_can_1 (on the display) is believed nowhere, coffee_can_2 (in the storage) is believed
    # on the display: the can seen on the display takes the name the KB believes there
    beliefs = {"coffee_can_1": "null", "coffee_can_2": "display_1"}
    with Engine(grocery_believing(tmp_path, beliefs), detector="svm") as engine:
        detections = seen_at_the_display(engine, "coffee_can_1")
        cans = [d.id for d in detections.values() if d.cls == "CoffeeCan"]
        assert cans == ["coffee_can_2"]


def test_the_shelf_side_panels_are_not_reported_as_items():
    # the front edges of display_1's side panels (y = +-0.49) were classified MilkCarton at
    # 0.94-0.97 from here; the milk carton is in the storage, and nothing else is unknown
    with Engine("grocery", detector="svm") as engine:
        for item in ("soup_can_1", "cookie_box_1"):       # the display's left end, two levels
            world = engine.world
            target = world.ground_truth_pose(item).position
            world.robot.set_base_pose(0.9, target[1] + CAMERA_Y_OFFSET, math.pi)
            for look_z in (0.45, 0.8):
                detections = engine.perception.perceive((0.0, target[1], look_z))
                assert detections
                assert all(d.cls not in ("MilkCarton", "unknown") for d in detections), detections


def test_a_segment_where_an_item_of_another_class_was_seen_takes_no_unseen_name():
    # the display's soup cans, unseen, could be any SoupCan segment on it, but not one standing
    # where the KB has seen coffee_can_1: that is the coffee can taken for a SoupCan
    with Engine("grocery", detector="svm") as engine:
        seen = seen_at_the_display(engine, "coffee_can_1")["coffee_can_1"]
        engine.kb.perceive("coffee_can_1", "CoffeeCan", seen.pose)           # what FindObj tells
        where = seen.pose.position
        beside = (where[0], where[1] + 0.3, where[2])
        # the naming step alone (the classifier's answer given): same spot -> unknown; elsewhere -> named
        assert engine.perception.svm._instances([("SoupCan", where)]) == [None]
        assert engine.perception.svm._instances([("SoupCan", beside)]) == ["soup_can_1"]



def test_a_fit_through_a_board_of_the_map_stands_on_the_board_its_points_are_above():
    # fulfillment seed 2: cereal_box_1 seen only in its lower part was completed downwards through
    # the board it stands on (centre z 1.094, 18 cm low), missed its own belief (0.14 m away, the
    # gate is 0.12) and took the name of the box behind it
    from perception.classify.model import Prediction
    from sim.cuboid_fit import CuboidFit
    from sim.svm_detector import settle

    with Engine("grocery", detector="svm") as engine:
        svm, size = engine.perception.svm, (0.16, 0.065, 0.24)
        standing = engine.world.ground_truth_pose("cereal_box_1")
        x, y, z = standing.position          # on level 2 (1.15) of display_1, levels 0.45, 0.8, 1.15

        def fit_at(dz: float, dx: float = 0.0) -> CuboidFit:
            return CuboidFit(type(standing).from_xyz_yaw(x + dx, y, z + dz, standing.yaw), size)

        for dz in (0.0, 0.025, -0.025):       # on it, floating or sunk within the tolerance: kept
            assert settle(fit_at(dz), np.array([1.2]), svm.boards) == fit_at(dz)
        assert settle(fit_at(-0.176, dx=0.6), np.array([1.2]), svm.boards) == fit_at(-0.176, dx=0.6)  # no board there
        raised = settle(fit_at(-0.176), np.array([1.16, 1.2, 1.22]), svm.boards)            # its points above the board: on it
        assert raised.pose.position[2] == pytest.approx(1.15 + 0.12) and raised.size == size
        lowered = settle(fit_at(-0.176), np.array([1.05]), svm.boards)          # seen under the board: the level below
        assert lowered.pose.position[2] == pytest.approx(0.8 + 0.12)
        assert settle(CuboidFit(type(standing).from_xyz_yaw(x, y, 0.45, 0.0), size), np.array([0.4]), svm.boards) is None
        # floating 10 cm above its board (completed upwards from its top part): lowered onto it
        floating = settle(fit_at(0.1), np.array([1.3, 1.35, 1.38]), svm.boards)
        assert floating.pose.position[2] == pytest.approx(1.15 + 0.12)
        # ... or onto the top of an item seen under it; and kept where lowering would hide its seen top
        on_item = settle(fit_at(0.1), np.array([1.4, 1.44]), svm.boards, tops=[(x, y + 0.01, 1.2)])
        assert on_item.pose.position[2] == pytest.approx(1.2 + 0.12)
        assert settle(fit_at(0.1), np.array([1.3, 1.52]), svm.boards) == fit_at(0.1)
        # named: the raised fit is cereal_box_1 seen before, not the unseen box behind it
        engine.kb.perceive("cereal_box_1", "CerealBox", type(standing).from_xyz_yaw(x - 0.04, y, z - 0.04, 0.0))
        box = Prediction("CerealBox", 0.98, "CerealBox")
        assert [n[0] for n in svm.name_fits([(box, fit_at(-0.176), 0.56)])] == ["cereal_box_2"]
        assert [n[0] for n in svm.name_fits([(box, raised, 0.56)])] == ["cereal_box_1"]


def test_two_fits_standing_in_one_place_are_one_item_named_once():
    # fulfillment seed 2: cereal_box_1 cut in two by what stands in front of it gave a second fit
    # 10 cm above the first, which took the name of the unseen box behind it
    from perception.classify.model import Prediction
    from sim.cuboid_fit import CuboidFit

    with Engine("grocery", detector="svm") as engine:
        svm, size = engine.perception.svm, (0.16, 0.065, 0.24)
        pose = engine.world.ground_truth_pose("cereal_box_1")
        x, y, z = pose.position
        box = Prediction("CerealBox", 0.98, "CerealBox")
        unsure = Prediction("unknown", 0.5, "CerealBox")
        low = CuboidFit(type(pose).from_xyz_yaw(x - 0.016, y - 0.012, z, 0.0), size)
        high = CuboidFit(type(pose).from_xyz_yaw(x, y - 0.009, z + 0.1, 0.0), size)
        behind = CuboidFit(type(pose).from_xyz_yaw(x - 0.18, y, z, 0.0), size)
        named = svm.name_fits([(box, low, 0.56), (box, high, 0.50)])
        assert [(n[0], n[2]) for n in named] == [("cereal_box_1", low)]
        # an unrecognised segment in the same place gives way to the recognised one, whatever it shows
        assert [n[0] for n in svm.name_fits([(unsure, high, 1.0), (box, low, 0.56)])] == ["cereal_box_1"]
        # two boxes one behind the other are two items
        assert [n[0] for n in svm.name_fits([(box, low, 0.56), (box, behind, 0.4)])] == ["cereal_box_1", "cereal_box_2"]


def test_a_segment_whose_points_stick_out_of_its_class_cuboid_takes_no_unseen_name():
    # fulfillment seed 2: a juice bottle and the snack can behind it, one segment 0.16 m across,
    # were taken for a CerealBox (fitted lying, 0.065 m across) and named the unseen cereal_box_2
    from perception.classify.model import Prediction
    from sim.cuboid_fit import CuboidFit
    from sim.svm_detector import agrees

    rng = np.random.default_rng(0)
    box = Prediction("CerealBox", 0.94, "CerealBox")
    with Engine("grocery", detector="svm") as engine:
        svm, pose = engine.perception.svm, engine.world.ground_truth_pose("cereal_box_1")
        fit = CuboidFit(pose, (0.065, 0.16, 0.24))          # yaw 0: 0.065 along x (depth), 0.16 along y
        x, y, z = pose.position
        inside = np.column_stack([rng.uniform(x - 0.03, x + 0.03, 200), rng.uniform(y - 0.08, y + 0.08, 200),
                                  rng.uniform(z - 0.12, z + 0.12, 200)])
        deep = inside + np.array([[0.0, 0.0, 0.0]] * 100 + [[-0.12, 0.0, 0.0]] * 100)   # a second item behind
        assert agrees(fit, inside) and not agrees(fit, deep)
        # named only where the geometry agrees (cereal_box_1 and 2 are unseen, believed on the display)
        assert svm.name_fits([(box, fit, 0.8, False)])[0][:2] == ("unknown_0", "unknown")
        assert svm.name_fits([(box, fit, 0.8, True)])[0][:2] == ("cereal_box_1", "CerealBox")
        # a box the KB has seen there keeps its name whatever its segment shows (its belief names it)
        engine.kb.perceive("cereal_box_1", "CerealBox", pose)
        assert svm.name_fits([(box, fit, 0.8, False)])[0][:2] == ("cereal_box_1", "CerealBox")


def test_two_boxes_one_behind_the_other_seen_from_the_side_are_two_items():
    # fulfillment seeds 2 and 3: from the side the two cereal boxes (2 cm apart, one behind the
    # other) are one segment 0.34 m deep; it was reported unknown or named as one box in between
    with Engine("grocery", detector="svm") as engine:
        world = engine.world
        front, back = (world.ground_truth_pose(i).position for i in ("cereal_box_1", "cereal_box_2"))
        world.robot.set_base_pose(0.8, front[1] + CAMERA_Y_OFFSET + 0.4, math.pi)
        boxes = [d for d in engine.perception.perceive((0.0, front[1], 1.27)) if d.cls == "CerealBox"]
        assert len(boxes) == 2
        for truth in (front, back):
            assert min(np.linalg.norm(np.subtract(d.pose.position[:2], truth[:2])) for d in boxes) < 0.05


def test_the_sliver_of_a_box_behind_is_cut_off_a_box_seen_from_the_side():
    # fulfillment seed 2: cereal_box_1 seen from the side with a sliver of cereal_box_2 behind it
    # was 0.2 m deep, fitted lying (0.24 m along the line of sight), and nothing could hide behind it
    from perception.image import Segment
    from sim.svm_detector import near_part

    rng = np.random.default_rng(1)
    box = np.column_stack([rng.uniform(0.01, 0.17, 400), rng.uniform(-0.39, -0.325, 400), rng.uniform(1.15, 1.39, 400)])
    sliver = np.column_stack([rng.uniform(-0.04, -0.01, 40), rng.uniform(-0.39, -0.325, 40), rng.uniform(1.15, 1.39, 40)])

    def segment(points):
        n = len(points)
        return Segment(np.ones((1, n), bool), np.arange(n), points, np.zeros((n, 3), np.uint8), 0.003, 1.15, 1.0)

    eye, size = (1.0, -0.36, 1.4), (0.16, 0.065, 0.24)
    near = near_part(segment(np.vstack([box, sliver])), eye, size)
    # the box whole, at most the sliver's near edge (within the slack of the box's depth)
    assert near is not None and len(box) <= len(near.points) < len(box) + len(sliver) / 2
    assert near.mask.sum() == len(near.points) and near.points[:, 0].min() >= 0.17 - 0.16 - 0.03 - 1e-9
    assert near_part(segment(box), eye, size) is None                    # nothing beyond the box: kept whole
    half = np.vstack([box, np.column_stack(
        [rng.uniform(-0.17, -0.01, 300), rng.uniform(-0.39, -0.325, 300), rng.uniform(1.15, 1.39, 300)])])
    assert near_part(segment(half), eye, size) is None                   # a second box, not a sliver
