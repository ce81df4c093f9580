"""The contact-stop fault: a motion of a chosen phase stops as a safety stop on contact
does (COLLISION, the named body, the way back), as often as configured, and bad
configurations are rejected naming the field."""

import numpy as np
import pytest

from core.errors import FaultConfigError, KnowplanError
from sim.execution import ExecutionStatus
from sim.faults import FaultConfig
from sim.world import SimWorld


def _arm_path(world):
    """Three arm configurations in free space in front of the robot (no real contact)."""
    ready = np.asarray(world.robot.ready_configuration, float)
    return [ready + np.array([0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]) * k for k in (1, 2, 3)]


def test_an_arm_motion_of_the_phase_stops_after_the_waypoints_with_the_named_contact():
    stop = {"phase": "postgrasp", "after_waypoints": 15, "contact": "display_1", "times": 1}
    with SimWorld("grocery", faults=FaultConfig(contact_stop=stop)) as world:
        world.robot.set_base_pose(1.5, 0.0, np.pi)
        path = _arm_path(world)
        start = world.robot.arm_configuration().copy()
        assert world.follow_arm_path(path, phase="lift").ok            # another phase: runs through
        world.robot.set_arm_configuration(start)
        world.step(2)
        result = world.follow_arm_path(path, phase="postgrasp")
        assert result.status is ExecutionStatus.COLLISION and result.contacts == ("display_1",)
        assert result.message == "arm stopped on contact with display_1"
        assert result.details["waypoint"] == 14 and result.details["of"] == 30   # 0.9 rad in 0.03 rad steps
        assert result.details["injected"]["phase"] == "postgrasp"
        # the way back as after a real stop: the vertices passed (the first, at waypoint 10), then the start
        retrace = result.details["retrace"]
        assert len(retrace) == 2 and np.allclose(retrace[0], path[0]) and np.allclose(retrace[1], start, atol=1e-3)
        # it froze where it stopped, between the first and second vertex
        q = world.robot.arm_configuration()
        assert path[0][0] - 0.05 < q[0] < path[1][0]
        assert world.follow_arm_path(retrace, phase="retrace").ok
        assert world.follow_arm_path(path, phase="postgrasp").ok       # times: 1, so the second runs through
        assert world.injector.contact_stops_fired == [1]


def test_a_stop_fires_times_times_and_a_short_path_stops_at_its_end():
    stops = [{"phase": "escape", "after_waypoints": 1000, "contact": "floor", "times": 2}]
    with SimWorld("grocery", faults=FaultConfig(contact_stop=stops)) as world:
        world.robot.set_base_pose(1.5, 0.0, np.pi)
        path = _arm_path(world)[:1]
        first = world.follow_arm_path(path, phase="escape")
        assert first.status is ExecutionStatus.COLLISION and first.details["waypoint"] == first.details["of"] - 1 == 9
        assert np.allclose(first.details["retrace"][0], world.robot.ready_configuration, atol=1e-3)
        assert world.follow_arm_path(path, phase="escape").contacts == ("floor",)
        assert world.follow_arm_path(path, phase="escape").ok
        assert world.follow_arm_path(path).ok                         # no phase never matches


def test_a_base_motion_of_the_phase_stops_on_the_named_body():
    stop = {"phase": "local_approach", "after_waypoints": 4, "contact": "coffee_can_1"}
    with SimWorld("grocery", faults=FaultConfig(contact_stop=stop)) as world:
        assert world.follow_base_path([(1.5, 1.0, np.pi)], phase="global_navigation").ok
        result = world.follow_base_path([(1.5, 0.0, np.pi)], phase="local_approach")
        assert result.status is ExecutionStatus.COLLISION and result.contacts == ("coffee_can_1",)
        assert result.details["waypoint"] == 3 and result.details["of"] == 20
        assert world.robot.base_pose().position[1] == pytest.approx(1.0 - 4 * 0.05, abs=1e-6)  # 4 steps of 5 cm
        assert world.follow_base_path([(1.5, 0.0, np.pi)], phase="local_approach").ok


@pytest.mark.parametrize("stop, field", [
    ({"contact": "display_1"}, "contact_stop.phase"),
    ({"phase": "lift"}, "contact_stop.contact"),
    ({"phase": "lift", "contact": "display_1", "after_waypoints": 0}, "contact_stop.after_waypoints"),
    ({"phase": "lift", "contact": "display_1", "after_waypoints": 2.5}, "contact_stop.after_waypoints"),
    ({"phase": "lift", "contact": "display_1", "times": -1}, "contact_stop.times"),
    ({"phase": "lift", "contact": "display_1", "when": 3}, "contact_stop: unknown keys"),
    ([{"phase": "lift", "contact": "display_1"}, "postgrasp"], "contact_stop[1]"),
    ([], "contact_stop"),
])
def test_a_bad_contact_stop_is_rejected_naming_the_field(stop, field):
    with pytest.raises(FaultConfigError, match=field.replace("[", r"\[").replace("]", r"\]")) as raised:
        FaultConfig(contact_stop=stop)
    assert isinstance(raised.value, ValueError) and isinstance(raised.value, KnowplanError)


def test_a_contact_stop_naming_no_body_of_the_world_is_rejected():
    with pytest.raises(FaultConfigError, match=r"contact_stop\.contact: unknown body 'shelf_9'; known: .*display_1"):
        SimWorld("grocery", faults=FaultConfig(contact_stop={"phase": "lift", "contact": "shelf_9"}))


def test_the_other_fault_fields_raise_fault_config_errors_too():
    with pytest.raises(FaultConfigError, match="grasp_slip_probability"):
        FaultConfig(grasp_slip_probability=2.0)
    with pytest.raises(FaultConfigError, match="base_slip_max_m"):
        FaultConfig(base_slip_max_m=-0.1)
