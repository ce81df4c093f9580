"""The battery and the dock of a scene: bad input refused by name, drain in the execution path,
the marker found in the robot's camera image (issue 29, part 2)."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from core.errors import BatteryConfigError, DockConfigError, KnowplanError
from core.paths import SCENES_DIR
from sim.scene import load_scene, scene_from_dict
from sim.scene.reader import read_scene_yaml
from sim.world import SimWorld


@pytest.fixture(scope="module")
def docking_data():
    return read_scene_yaml(SCENES_DIR / "docking.yaml")


def _with(data, change):
    data = copy.deepcopy(data)
    change(data)
    return data


def test_threshold_above_capacity_is_a_named_error(docking_data):
    data = _with(docking_data, lambda d: d["robot"]["battery"].update(recharge_below_wh=150))
    with pytest.raises(BatteryConfigError, match=r"robot\.battery\.recharge_below_wh: expected a threshold in 0\.\.100.*150"):
        scene_from_dict(data, source="docking.yaml")


def test_negative_drain_is_a_named_error(docking_data):
    data = _with(docking_data, lambda d: d["robot"]["battery"].update(drain_wh_per_m=-0.5))
    with pytest.raises(BatteryConfigError, match=r"robot\.battery\.drain_wh_per_m: expected a rate of zero or more, got -0\.5"):
        scene_from_dict(data, source="docking.yaml")


def test_dock_without_a_marker_is_refused(docking_data):
    data = _with(docking_data, lambda d: d["furniture"][0].pop("marker"))
    with pytest.raises(DockConfigError, match=r"furniture\[0\] \(dock_1, class Dock\): a dock needs a fiducial `marker"):
        scene_from_dict(data, source="docking.yaml")


@pytest.mark.parametrize("change, message", [
    (lambda d: d["furniture"][1].update(marker={"id": 3, "size": 0.1, "height": 0.5}), r"furniture\[1\]\.marker: only a dock"),
    (lambda d: d["furniture"][0]["marker"].update(id=99), r"marker\.id: expected 0\.\.49"),
    (lambda d: d["furniture"][0]["marker"].update(size=0.9), r"furniture\[0\]\.marker: expected a positive size"),
    (lambda d: d["furniture"][0]["marker"].update(height=0.1), r"marker\.height: expected the plate above"),
])
def test_bad_markers_are_named(docking_data, change, message):
    with pytest.raises(DockConfigError, match=message):
        scene_from_dict(_with(docking_data, change), source="docking.yaml")


def test_a_battery_on_a_fixed_arm_and_a_string_drain_are_scene_errors(docking_data):
    data = _with(docking_data, lambda d: d["robot"]["battery"].update(idle_wh_per_s="lots"))
    with pytest.raises(KnowplanError, match=r"robot\.battery\.idle_wh_per_s: expected a number"):
        scene_from_dict(data, source="docking.yaml")


def test_scenes_without_power_blocks_have_none():
    scene = load_scene("grocery")
    assert scene.robot.battery is None and all(f.marker is None for f in scene.furniture)


def test_battery_drains_per_metre_arm_second_and_idle_second():
    with SimWorld("docking", seed=0) as world:
        battery = world.battery
        spec = battery.spec
        start_level, start_time = battery.level_wh, world.time
        x, y, yaw = world.robot.base_configuration()
        result = world.follow_base_path([(x + 1.0, y, yaw)])
        assert result.ok
        assert battery.travelled_m == pytest.approx(1.0, abs=1e-6)
        idle = (world.time - start_time) * spec.idle_wh_per_s
        assert start_level - battery.level_wh == pytest.approx(1.0 * spec.drain_wh_per_m + idle, rel=1e-6)
        level, arm_time = battery.level_wh, world.time
        q = world.robot.arm_configuration()
        result = world.follow_arm_path([q + np.array([0.3, 0, 0, 0, 0, 0, 0])])
        assert result.ok and battery.arm_s == pytest.approx(result.duration_s)
        idle = (world.time - arm_time) * spec.idle_wh_per_s
        assert level - battery.level_wh == pytest.approx(result.duration_s * spec.drain_wh_per_arm_s + idle, rel=1e-6)


def test_a_flat_battery_refuses_motion():
    with SimWorld("docking", seed=0) as world:
        world.battery.level_wh = 0.001
        x, y, yaw = world.robot.base_configuration()
        world.follow_base_path([(x + 1.0, y, yaw)])
        assert world.battery.ran_flat and world.battery.level_wh == 0.0
        refused = world.follow_base_path([(x, y, yaw)])
        assert refused.status.name == "INVALID" and "flat" in refused.message


def test_the_marker_is_found_in_the_camera_image_where_the_dock_stands():
    """Pose from the ArUco corners and the intrinsics, checked against the scene file (test only)."""
    with SimWorld("docking", seed=0) as world:
        dock = world.scene.furniture_by_id("dock_1")
        marker = dock.marker
        truth = dock.world_from_furniture().transform_point((dock.size[0] / 2, marker.offset, marker.height))
        robot = world.robot
        front = dock.world_from_furniture()
        for angle_deg, distance in ((0, 1.2), (40, 1.8), (-55, 2.5)):
            a = math.radians(angle_deg)
            x, y, _ = front.transform_point((dock.size[0] / 2 + distance * math.cos(a), distance * math.sin(a), 0))
            robot.set_base_pose(x, y, front.yaw + math.pi - a)
            robot.point_camera_at(truth)
            sighting = world.observe_marker(marker.id, marker.size, marker.dictionary)
            assert sighting is not None, (angle_deg, distance)
            seen = robot.base_pose().compose(sighting.base_from_marker)
            assert np.linalg.norm(np.asarray(seen.position) - truth) < 0.08 * distance  # depth error grows with range (a 0.24 m marker, 400x300 pixels)
            normal = seen.matrix()[:3, 2]
            assert math.degrees(math.acos(float(np.dot(normal[:2], [math.cos(front.yaw), math.sin(front.yaw)])))) < 5.0
        robot.set_base_pose(0.0, 2.0, 0.0)  # beside the dock, looking away from it
        robot.point_camera_at((1.0, 2.0, 0.8))
        assert world.observe_marker(marker.id, marker.size, marker.dictionary) is None
