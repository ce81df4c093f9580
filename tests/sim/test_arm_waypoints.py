"""Arm execution cuts a planned path into waypoints along its straight edges: a densely
interpolated edge is not slowed down by rounding each short piece up to whole steps
(issue 25, speed), the corners stay waypoints, and the vertices passed are counted as
before (the retrace after a stop)."""

import numpy as np

from motion.arm.planner import interpolate
from sim.execution import ARM_STEP_RAD, SUBSTEPS, arm_waypoints


def _two_edges():
    """Two straight edges of 0.6 rad in two joints at once, then 0.3 rad in a third."""
    a = np.zeros(7)
    b = a + np.array([0.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.6])
    c = b + np.array([0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0])
    return a, b, c


def test_a_dense_straight_edge_takes_the_waypoints_of_the_edge():
    a, b, c = _two_edges()
    dense = interpolate([a, b, c], 0.05)       # as the planner returns it: pieces 0.05 rad (L2)
    waypoints, reached = arm_waypoints(dense, ARM_STEP_RAD)
    # 0.6 / 0.03 = 20 and 0.3 / 0.03 = 10; each 0.035 rad piece cut alone took two (34 + 12)
    assert len(waypoints) == 30
    steps = [float(np.max(np.abs(q - p))) for p, q in zip([a] + waypoints, waypoints)]
    assert max(steps) <= ARM_STEP_RAD + 1e-12
    assert any(np.allclose(q, b) for q in waypoints)          # the corner is a waypoint
    assert np.allclose(waypoints[-1], c)
    assert len(reached) == len(dense) - 1 and np.all(np.diff(reached) >= 0)
    corner = next(i for i, q in enumerate(dense) if np.allclose(q, b))
    assert reached[corner - 1] == 20 and reached[-1] == 30


def test_waypoints_of_sparse_vertices_and_repeats():
    a, b, c = _two_edges()
    waypoints, reached = arm_waypoints([a, a, b, b, c], ARM_STEP_RAD)
    assert len(waypoints) == 30 and list(reached) == [1, 20, 20, 30]
    still, reached = arm_waypoints([a, a], ARM_STEP_RAD)
    assert len(still) == 1 and list(reached) == [1]


def test_a_dense_path_costs_the_physics_steps_of_its_edges(grocery):
    world = grocery
    world.robot.set_base_pose(1.5, 0.0, np.pi)
    start = np.asarray(world.robot.arm_configuration(), float)
    goal = start + np.array([0.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.6])
    before = world.steps
    assert world.follow_arm_path(interpolate([start, goal], 0.05)[1:]).ok
    # 20 waypoints of SUBSTEPS steps, then at most 60 steps to converge (34 waypoints before)
    assert world.steps - before <= 20 * SUBSTEPS + 60
    assert np.allclose(world.robot.arm_configuration(), goal, atol=5e-3)
