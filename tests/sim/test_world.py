"""The PyBullet world, the robots and execution (grasp, carry, release, faults)."""

import numpy as np
import pytest

from motion import InverseKinematics
from sim.execution import ExecutionStatus, unexpected_contacts
from sim.faults import FaultConfig
from sim.world import SimWorld

from core.geometry import Pose, quaternion_from_rotation


def side_grasp_orientation(approach):
    """ee orientation: z along the horizontal approach, x up (fingers close horizontally)."""
    z = np.asarray(approach, float) / np.linalg.norm(approach)
    x = np.array([0.0, 0.0, 1.0])
    return quaternion_from_rotation(np.column_stack([x, np.cross(z, x), z]))


def pose_at(point, approach):
    return Pose(tuple(float(v) for v in point), side_grasp_orientation(approach))


def solve_ik(robot, pose, *, seeds=()):
    """Arm configuration putting the robot's ``ee_link`` at ``pose`` (base fixed), or None.

    The planner's solver (``motion.InverseKinematics``) on the robot's arm, tried
    from the given seeds first (so a pregrasp leads to the grasp next to it), then the
    current and ready configurations and seeded random ones; 3 mm / 0.03 rad.
    """
    ik = InverseKinematics(robot.client, robot.body, robot.arm_joints, robot.ee_link, robot.arm_limits(),
                           ready_q=robot.ready_configuration)
    rng = np.random.default_rng(0)
    candidates = [*(s for s in seeds if s is not None), *ik.seeds(rng, 10)]
    return ik.solve(pose, seeds=candidates, position_tolerance=0.003, orientation_tolerance=0.03)


def test_items_rest_where_the_scene_puts_them(grocery):
    for item in grocery.scene.items:
        truth = np.asarray(grocery.ground_truth_pose(item.id).position)
        assert np.allclose(truth, grocery.scene.item_world_pose(item).position, atol=0.01), item.id
    assert grocery.name_of(grocery.body_of("display_1")) == "display_1"
    assert grocery.robot.body not in grocery.obstacle_bodies()
    assert grocery.body_of("coffee_can_1") not in grocery.obstacle_bodies(exclude=["coffee_can_1"])


def test_snapshot_writes_a_png(grocery, tmp_path):
    path = grocery.snapshot(tmp_path / "overview.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 5000


def test_mobile_panda_geometry(grocery):
    robot = grocery.robot
    assert len(robot.arm_joints) == 7 and len(robot.base_joints) == 3 and len(robot.finger_joints) == 2
    assert robot.shoulder_height() == pytest.approx(1.0, abs=0.002)
    assert robot.gripper_opening() == pytest.approx(robot.max_opening, abs=1e-3)
    robot.set_base_pose(1.0, -0.5, 0.3)
    assert robot.base_pose().position[:2] == pytest.approx((1.0, -0.5)) and robot.base_pose().yaw == pytest.approx(0.3)
    lower, upper = robot.arm_limits()
    assert np.all(lower <= robot.ready_configuration) and np.all(robot.ready_configuration <= upper)
    robot.point_camera_at((0.0, -0.5, 0.9))
    camera = robot.camera_pose()
    direction = camera.matrix()[:3, 0]
    to_target = np.subtract((0.0, -0.5, 0.9), camera.position)
    assert np.dot(direction, to_target / np.linalg.norm(to_target)) > 0.99


@pytest.mark.parametrize("furniture_id", ["display_1", "storage_1"])
def test_every_shelf_item_is_reachable_by_a_horizontal_side_grasp(grocery, furniture_id):
    """Base 0.52 m in front of the shelf, in line with the item: IK within limits for all levels."""
    furniture = grocery.scene.furniture_by_id(furniture_id)
    world_from_shelf = furniture.world_from_furniture()
    approach = -world_from_shelf.matrix()[:3, 0]
    for item in grocery.scene.items_on(furniture_id):
        base = world_from_shelf.transform_point((0.72, item.placement.offset[1], 0.0))
        grocery.robot.set_base_pose(base[0], base[1], furniture.pose.yaw + np.pi)
        target = grocery.scene.item_world_pose(item).position
        assert solve_ik(grocery.robot, pose_at(target, approach)) is not None, item.id


def _pick(world, item_id, base=(0.72, 0.0, np.pi), approach=(-1.0, 0.0, 0.0)):
    robot = world.robot
    robot.set_base_pose(*base)
    target = np.asarray(world.ground_truth_pose(item_id).position)
    back = -np.asarray(approach)
    outside = solve_ik(robot, pose_at(target + 0.25 * back, approach))
    pre = solve_ik(robot, pose_at(target + 0.08 * back, approach), seeds=[outside])
    grasp = solve_ik(robot, pose_at(target, approach), seeds=[pre])
    assert outside is not None and pre is not None and grasp is not None
    to_pre = world.follow_arm_path([outside, pre])
    assert to_pre.status is ExecutionStatus.SUCCEEDED, to_pre.message
    assert world.follow_arm_path([grasp], allowed_contacts=[item_id]).ok
    closed = world.close_gripper()
    assert closed.status is ExecutionStatus.SUCCEEDED and closed.held == item_id
    lift = solve_ik(robot, pose_at(target + [0, 0, 0.02], approach), seeds=[grasp])
    retreat = solve_ik(robot, pose_at(target + [0, 0, 0.02] + 0.15 * back, approach), seeds=[lift])
    return pre, grasp, lift, retreat


def test_grasped_object_moves_with_the_hand_and_settles_on_the_counter(grocery):
    _, _, lift, retreat = _pick(grocery, "coffee_can_1")
    hand_before = np.asarray(grocery.robot.ee_pose().position)
    can_before = np.asarray(grocery.ground_truth_pose("coffee_can_1").position)
    moved = grocery.follow_arm_path([lift, retreat], held="coffee_can_1", allowed_contacts=["display_1"])
    assert moved.ok, moved.message
    assert grocery.held_object() == "coffee_can_1"
    hand_moved = np.asarray(grocery.robot.ee_pose().position) - hand_before
    can_moved = np.asarray(grocery.ground_truth_pose("coffee_can_1").position) - can_before
    assert np.linalg.norm(hand_moved) > 0.1 and np.allclose(can_moved, hand_moved, atol=0.01)
    assert grocery.follow_base_path([(1.0, 1.0, np.pi / 2), (1.5, 1.68, np.pi / 2)]).ok
    assert np.linalg.norm(np.asarray(grocery.ground_truth_pose("coffee_can_1").position)
                          - grocery.robot.ee_pose().position) < 0.06          # carried along to the counter
    robot = grocery.robot
    place = solve_ik(robot, pose_at((1.5, 2.35, 0.75 + 0.065 + 0.01), (0.0, 1.0, 0.0)))
    assert place is not None
    result = grocery.follow_arm_path([place], held="coffee_can_1", allowed_contacts=["counter_1"])
    assert result.ok, result.message
    assert grocery.open_gripper().details["released"] == "coffee_can_1"
    assert grocery.held_object() is None
    settled = grocery.ground_truth_pose("coffee_can_1").position
    assert settled[2] == pytest.approx(0.75 + 0.065, abs=0.01)                   # standing on the counter top
    assert abs(settled[1] - 2.35) < 0.03


def test_closing_on_nothing_reports_it(grocery):
    result = grocery.close_gripper()
    assert result.status is ExecutionStatus.NOTHING_GRASPED and grocery.held_object() is None


def test_arm_collision_is_reported_by_name(grocery):
    robot = grocery.robot
    robot.set_base_pose(0.72, 0.0, np.pi)
    target = np.asarray(grocery.ground_truth_pose("coffee_can_1").position)
    outside = solve_ik(robot, pose_at(target + [0.25, 0, 0], (-1.0, 0.0, 0.0)))
    through = solve_ik(robot, pose_at(target + [-0.05, 0, 0], (-1.0, 0.0, 0.0)), seeds=[outside])
    result = grocery.follow_arm_path([outside, through])
    assert result.status is ExecutionStatus.COLLISION
    assert set(result.contacts) & {"coffee_can_1", "display_1"} and "robot_1" not in result.contacts


def test_grasp_slip_with_probability_one_drops_the_object_back_on_its_shelf_during_the_lift():
    with SimWorld("grocery", faults=FaultConfig(grasp_slip_probability=1.0, seed=3)) as world:
        _, _, lift, retreat = _pick(world, "coffee_can_1")
        grasped_at = np.asarray(world.ground_truth_pose("coffee_can_1").position)
        result = world.follow_arm_path([lift, retreat], held="coffee_can_1", allowed_contacts=["display_1"])
        assert result.status is ExecutionStatus.DROPPED and result.details["dropped"] == "coffee_can_1"
        assert "lifting" in result.message
        assert world.held_object() is None
        # the slip came in the lift (first segment), before the retreat: the hand is still at the shelf
        assert np.linalg.norm(np.asarray(world.robot.ee_pose().position)[:2] - grasped_at[:2]) < 0.08
        fallen = world.ground_truth_pose("coffee_can_1")
        assert fallen.position[2] == pytest.approx(0.80 + 0.065, abs=0.01)     # back onto the middle board
        assert np.linalg.norm(np.subtract(fallen.position[:2], grasped_at[:2])) < 0.03
        assert fallen.matrix()[2, 2] > 0.95                                     # standing upright
        assert world.follow_arm_path([retreat], allowed_contacts=["coffee_can_1"]).ok   # the hand leaves without it
        assert np.linalg.norm(np.subtract(world.ground_truth_pose("coffee_can_1").position, fallen.position)) < 0.02


def test_transport_slip_drops_the_object_midway_through_a_carrying_motion():
    faults = FaultConfig(grasp_slip_probability=1.0, grasp_slip_phase="transport", seed=3)
    with SimWorld("grocery", faults=faults) as world:
        _, _, lift, retreat = _pick(world, "coffee_can_1")
        result = world.follow_arm_path([lift, retreat], held="coffee_can_1", allowed_contacts=["display_1"])
        assert result.status is ExecutionStatus.DROPPED and "transport" in result.message
        assert world.held_object() is None


def test_no_slip_without_probability_and_bad_phase_is_rejected():
    with pytest.raises(ValueError, match="grasp_slip_phase"):
        FaultConfig(grasp_slip_phase="sometimes")
    with SimWorld("grocery", faults=FaultConfig(grasp_slip_probability=0.0, seed=3)) as world:
        _, _, lift, retreat = _pick(world, "coffee_can_1")
        assert world.follow_arm_path([lift, retreat], held="coffee_can_1", allowed_contacts=["display_1"]).ok
        assert world.held_object() == "coffee_can_1"


def test_base_slip_stops_short_and_base_collision_names_the_furniture():
    with SimWorld("grocery", faults=FaultConfig(base_slip_max_m=0.1, seed=1)) as world:
        result = world.follow_base_path([(1.5, 0.5, np.pi)])
        assert result.status is ExecutionStatus.STOPPED_SHORT
        reached = world.robot.base_pose().position
        assert 0.005 < np.hypot(reached[0] - 1.5, reached[1] - 0.5) <= 0.1 + 1e-6
        crash = world.follow_base_path([(0.3, 0.0, np.pi)])
        assert crash.status is ExecutionStatus.COLLISION and crash.contacts == ("display_1",)


def test_extra_obstacle_appears_at_the_configured_action():
    spec = {"at_action": 1, "size": [0.3, 0.3, 0.5], "pose": {"x": 1.5, "y": 0.8, "z": 0.25}}
    with SimWorld("grocery", faults=FaultConfig(extra_obstacle=spec)) as world:
        assert world.follow_base_path([(1.5, 1.4, np.pi / 2)]).ok          # action 0: nothing yet
        result = world.follow_base_path([(1.5, 0.3, np.pi / 2)])           # action 1: the box appears
        assert result.status is ExecutionStatus.COLLISION and result.contacts == ("obstacle_1",)


def test_fixed_panda_world():
    with SimWorld("tabletop_clutter") as world:
        robot = world.robot
        assert robot.base_joints == () and len(robot.arm_joints) == 7
        assert world.follow_base_path([(0.1, 0.0, 0.0)]).status is ExecutionStatus.INVALID
        target = world.ground_truth_pose("soda_can_1").position
        assert solve_ik(robot, pose_at(target, (1.0, 0.0, 0.0))) is not None


def test_a_contact_present_at_the_start_is_tolerated_while_the_motion_leaves_it(grocery):
    """The hand resting on a board: rising off it runs; sliding along it into an item stops
    on the item (the lingering board contact does not hide a new one)."""
    robot = grocery.robot
    robot.set_base_pose(0.72, 0.36, np.pi)
    on_board = solve_ik(robot, pose_at((0.05, 0.36, 0.82), (-1.0, 0.0, 0.0)))
    robot.set_arm_configuration(on_board)
    grocery.step(2)
    assert unexpected_contacts(grocery) == ["display_1"]
    above = solve_ik(robot, pose_at((0.05, 0.36, 0.90), (-1.0, 0.0, 0.0)), seeds=[on_board])
    assert grocery.follow_arm_path([above]).ok
    robot.set_arm_configuration(on_board)
    grocery.step(2)
    along = solve_ik(robot, pose_at((0.05, 0.10, 0.82), (-1.0, 0.0, 0.0)), seeds=[on_board])
    slid = grocery.follow_arm_path([along])
    assert slid.status is ExecutionStatus.COLLISION and slid.contacts == ("snack_can_1",)


def test_a_base_overlap_present_at_the_start_is_tolerated_while_the_base_leaves_it(grocery):
    """The folded arm starting inside the display's front (against chips_tube_1 and the top
    board): backing away runs; driving along the front stops on the next item it meets
    (the lingering overlaps do not hide a new one)."""
    robot = grocery.robot
    robot.set_base_pose(0.42, 0.0, np.pi)
    assert grocery.follow_base_path([(1.0, 0.0, np.pi)]).ok
    robot.set_base_pose(0.42, 0.0, np.pi)
    along = grocery.follow_base_path([(0.42, 1.2, np.pi)])
    assert along.status is ExecutionStatus.COLLISION and along.contacts == ("mug_1",)
