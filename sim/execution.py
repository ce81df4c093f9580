"""Execution of motions in the simulator, with collision monitoring and faults.

Arm paths run under position control while physics steps; every contact of the
robot or the held object with a body that is not allowed is reported by name and
stops the motion (a safety stop). A grasp is a fixed constraint between the hand
and the object found between the closed fingers. Released objects settle under
physics, so a badly placed object falls and later perception shows it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from core.status import ExecutionStatus  # re-exported: sim.execution.ExecutionStatus
from core.geometry import Pose
from sim.waypoints import arm_waypoints  # re-exported: sim.execution.arm_waypoints

ARM_STEP_RAD = 0.03       # interpolation step of arm paths
BASE_STEP_M = 0.05        # interpolation step of base paths
BASE_STEP_RAD = 0.1
ARM_FORCE = 250.0
FINGER_FORCE = 40.0
SUBSTEPS = 4              # physics steps per interpolated waypoint
LINGER_WAYPOINTS = 20     # how long a contact present at a motion's start may last


@dataclass(frozen=True)
class ExecutionResult:
    """What an execution call did. ``contacts`` names the bodies hit (COLLISION)."""

    status: ExecutionStatus
    action: str
    contacts: tuple[str, ...] = ()
    held: str | None = None
    duration_s: float = 0.0
    message: str = ""
    details: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status is ExecutionStatus.SUCCEEDED


# ------------------------------------------------------------------ contacts
def unexpected_contacts(world, allowed_names=()) -> list[str]:
    """Names of bodies touching the robot or the held object that are not allowed."""
    robot = world.robot.body
    held_body = world.body_of(world.grasped) if world.grasped else None
    allowed = {world.body_of(n) for n in allowed_names if n in world._bodies} | {robot}
    if held_body is not None:
        allowed.add(held_body)
    hits = set()
    for body in ([robot] + ([held_body] if held_body is not None else [])):
        for contact in p.getContactPoints(bodyA=body, physicsClientId=world.client):
            other = contact[2]
            if other in allowed:
                continue
            if contact[8] > 0.0005 and contact[9] <= 0.0:   # a speculative contact point, not touching
                continue
            hits.add(world.name_of(other))
    return sorted(hits)


# ------------------------------------------------------------------ arm
def follow_arm_path(world, path, *, held=None, allowed_contacts=(), phase: str = "") -> ExecutionResult:
    """Run a joint-space path (list of 7-vectors) with position control.

    ``held`` names the object the caller believes is in the hand (checked against the
    constraint); ``allowed_contacts`` names bodies that may be touched (the support of
    the object being grasped or placed, the object itself); ``phase`` says what the
    motion is for (e.g. ``"postgrasp"``; "" for none), which the ``contact_stop`` fault
    matches. Grasp slip (faults) drops the held object and returns DROPPED: a failed
    grasp (the default ``lift`` phase) in the first carrying motion after the grasp,
    once the object has risen a centimetre, so it falls back onto its support; in the
    ``transport`` phase midway through any carrying motion. A contact stop (faults)
    ends the motion as a real safety stop on contact does (COLLISION).
    """
    world.begin_action()
    start_time = world.time
    robot = world.robot
    path = [np.asarray(q, float) for q in path]
    if not path or any(q.shape != (7,) for q in path):
        return ExecutionResult(ExecutionStatus.INVALID, "arm", message="expected a list of 7-vectors")
    allowed = set(allowed_contacts) | ({held} if held else set())
    start_q = robot.arm_configuration()
    waypoints, segment_ends = arm_waypoints([start_q] + path, ARM_STEP_RAD)
    slip_at = None                        # transport phase: midway through a carrying motion
    lift_slip_end = None                  # lift phase: by the end of the first segment at the latest
    if world.grasped and world.slip_pending:
        lift_slip_end = int(segment_ends[0]) - 1
    elif world.grasped and world.injector.slip_in_transport():
        slip_at = len(waypoints) // 2
    # a contact already there at the start (a carried item resting a hair against a board)
    # is tolerated while the motion leaves it, for the first LINGER_WAYPOINTS at most
    lingering = set(unexpected_contacts(world, allowed))
    stop = world.injector.contact_stop(phase)       # faults: a safety stop at this phase
    stop_at = min(stop["after_waypoints"], len(waypoints)) - 1 if stop else None
    for index, q in enumerate(waypoints):
        if slip_at is not None and index == slip_at:
            return _slip(world, start_time, "during transport")
        p.setJointMotorControlArray(robot.body, list(robot.arm_joints), p.POSITION_CONTROL, targetPositions=list(q),
                                    forces=[ARM_FORCE] * 7, physicsClientId=world.client)
        world.step(SUBSTEPS)
        if lift_slip_end is not None and (index >= lift_slip_end or _lifted(world) >= world.faults.slip_lift_m):
            return _slip(world, start_time, "while lifting it off its support")
        hits, lingering = _beyond_lingering(unexpected_contacts(world, allowed), lingering, index)
        injected = {}
        if not hits and index == stop_at:
            hits, injected = [stop["contact"]], {"injected": {"fault": "contact_stop", **stop}}
        if hits:
            _freeze_arm(world)
            return ExecutionResult(ExecutionStatus.COLLISION, "arm", contacts=tuple(hits), held=world.held_object(),
                                   duration_s=world.time - start_time,
                                   message=f"arm stopped on contact with {', '.join(hits)}",
                                   details={"waypoint": index, "of": len(waypoints),
                                            # the way back: the path's vertices passed, to its start
                                            "retrace": [start_q.copy()] if index < segment_ends[0] else
                                            [np.asarray(v).copy() for v in reversed([start_q] + path[:int(np.searchsorted(segment_ends, index, side="right"))])],
                                            "touching": _who_touches(world, hits),
                                            "tracking_error_rad": float(np.max(np.abs(robot.arm_configuration() - q))),
                                            **injected})
    _converge(world, path[-1])
    return ExecutionResult(ExecutionStatus.SUCCEEDED, "arm", held=world.held_object(),
                           duration_s=world.time - start_time)


def _beyond_lingering(hits, lingering: set, index: int) -> tuple[list[str], set]:
    """The contacts at waypoint ``index`` that stop a motion, and the start contacts still
    tolerated: those present since the start, while they last, for LINGER_WAYPOINTS."""
    lingering = lingering & set(hits) if index < LINGER_WAYPOINTS else set()
    return [h for h in hits if h not in lingering], lingering


def _who_touches(world, names) -> list[str]:
    """Which part of the robot (link name) or the held object touches each named body."""
    robot = world.robot.body
    bodies = {world.body_of(n): n for n in names if n in world._bodies}
    touching = set()
    for body in [robot] + ([world.body_of(world.grasped)] if world.grasped else []):
        for contact in p.getContactPoints(bodyA=body, physicsClientId=world.client):
            if contact[2] in bodies:
                if body == robot:
                    link = contact[3]
                    part = p.getJointInfo(robot, link, physicsClientId=world.client)[12].decode() if link >= 0 else "base"
                else:
                    part = world.grasped
                touching.add(f"{part}-{bodies[contact[2]]}")
    return sorted(touching)


def _lifted(world) -> float:
    """How far the held object has risen since the grasp (metres)."""
    z = p.getBasePositionAndOrientation(world.body_of(world.grasped), physicsClientId=world.client)[0][2]
    return float(z - world.grasp_z)


def _slip(world, start_time: float, when: str) -> ExecutionResult:
    """The held object slips out: the constraint goes, the fingers open, physics settles."""
    dropped = world.grasped
    robot = world.robot
    _freeze_arm(world)
    _release_constraint(world)
    _drive_fingers(world, robot.max_opening, steps=30)
    world.settle(0.5)
    return ExecutionResult(ExecutionStatus.DROPPED, "arm", held=None, duration_s=world.time - start_time,
                           message=f"{dropped} slipped out of the hand {when}",
                           details={"dropped": dropped, "when": when})


def _converge(world, q, steps: int = 60, tolerance: float = 2e-3) -> None:
    """Let the position controller reach the last waypoint."""
    for _ in range(steps // 5):
        if np.max(np.abs(world.robot.arm_configuration() - q)) < tolerance:
            return
        world.step(5)


def _freeze_arm(world) -> None:
    robot = world.robot
    q = robot.arm_configuration()
    p.setJointMotorControlArray(robot.body, list(robot.arm_joints), p.POSITION_CONTROL, targetPositions=list(q),
                                forces=[ARM_FORCE] * 7, physicsClientId=world.client)


# ------------------------------------------------------------------ gripper
def _drive_fingers(world, opening: float, steps: int) -> None:
    robot = world.robot
    half = opening / 2.0
    p.setJointMotorControlArray(robot.body, list(robot.finger_joints), p.POSITION_CONTROL,
                                targetPositions=[half, half], forces=[FINGER_FORCE] * 2, physicsClientId=world.client)
    world.step(steps)


def object_between_fingers(world) -> str | None:
    """The movable object both fingers touch, if any."""
    robot = world.robot
    touched = []
    for finger in robot.finger_joints:
        names = set()
        for contact in p.getContactPoints(bodyA=robot.body, linkIndexA=finger, physicsClientId=world.client):
            name = world.name_of(contact[2])
            if name in world.item_ids():
                names.add(name)
        touched.append(names)
    common = touched[0] & touched[1]
    return sorted(common)[0] if common else None


def close_gripper(world) -> ExecutionResult:
    """Close the fingers; an object between them is attached by a fixed constraint."""
    world.begin_action()
    start = world.time
    if world.grasped:
        return ExecutionResult(ExecutionStatus.SUCCEEDED, "close_gripper", held=world.grasped,
                               duration_s=0.0, message="already holding")
    _drive_fingers(world, 0.0, steps=90)
    name = object_between_fingers(world)
    if name is None:
        return ExecutionResult(ExecutionStatus.NOTHING_GRASPED, "close_gripper", duration_s=world.time - start,
                               message="the fingers closed on nothing",
                               details={"opening": world.robot.gripper_opening()})
    _attach(world, name)
    return ExecutionResult(ExecutionStatus.SUCCEEDED, "close_gripper", held=name, duration_s=world.time - start,
                           details={"opening": world.robot.gripper_opening()})


def _attach(world, name: str) -> None:
    robot = world.robot
    body = world.body_of(name)
    world_from_hand = _hand_com_pose(world)
    position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=world.client)
    hand_from_object = world_from_hand.inverse().compose(Pose(tuple(position), tuple(orientation)))
    world.grasp_constraint = p.createConstraint(
        robot.body, robot.hand_link, body, -1, p.JOINT_FIXED, [0, 0, 0],
        parentFramePosition=list(hand_from_object.position), childFramePosition=[0, 0, 0],
        parentFrameOrientation=list(hand_from_object.orientation), physicsClientId=world.client)
    p.changeConstraint(world.grasp_constraint, maxForce=500, physicsClientId=world.client)
    world.grasped = name
    world.hand_from_object = hand_from_object
    world.grasp_z = float(position[2])
    world.slip_pending = world.injector.slip_on_grasp()   # a failed grasp slips during the lift


def _hand_com_pose(world) -> Pose:
    """The hand's centre-of-mass frame: PyBullet constraint frames are relative to it."""
    state = p.getLinkState(world.robot.body, world.robot.hand_link, computeForwardKinematics=True,
                           physicsClientId=world.client)
    return Pose(tuple(state[0]), tuple(state[1]))


def _release_constraint(world) -> None:
    if world.grasp_constraint is not None:
        p.removeConstraint(world.grasp_constraint, physicsClientId=world.client)
    world.grasp_constraint = None
    world.grasped = None
    world.hand_from_object = None
    world.slip_pending = False


def open_gripper(world, *, settle_s: float = 0.5) -> ExecutionResult:
    """Release: remove the constraint, open the fingers, let physics settle."""
    world.begin_action()
    start = world.time
    released = world.grasped
    # the fingers part first, then the object is let go: held by the constraint while
    # they open, it is not dragged along by either finger and stands between them
    _drive_fingers(world, world.robot.max_opening, steps=60)
    _release_constraint(world)
    world.settle(settle_s)
    return ExecutionResult(ExecutionStatus.SUCCEEDED, "open_gripper", duration_s=world.time - start,
                           details={"released": released})


def hand_contacts(world, name: str) -> tuple[tuple[str, tuple[float, float, float], float, tuple], ...]:
    """Where the robot touches ``name`` now: (link name, unit normal from the object toward
    the robot, normal force in newtons, the contact point on the robot in the world frame)
    for each touching contact point, strongest first. A released item still pressed on a
    finger or the palm shows here at once; where the palm and the pads touch a held item
    says where it sits in the hand (``tmi.actions.in_hand``)."""
    robot, body = world.robot.body, world.body_of(name)
    found = []
    for contact in p.getContactPoints(bodyA=robot, bodyB=body, physicsClientId=world.client):
        if contact[8] > 0.0005:          # a speculative point, not touching
            continue
        link = contact[3]
        part = p.getJointInfo(robot, link, physicsClientId=world.client)[12].decode() if link >= 0 else "base"
        found.append((part, tuple(float(v) for v in contact[7]), float(contact[9]),
                      tuple(float(v) for v in contact[5])))
    return tuple(sorted(found, key=lambda c: -c[2]))


def held_object(world) -> str | None:
    """The held object: a grasp constraint exists and the fingers did not close fully."""
    if world.grasp_constraint is None:
        return None
    return world.grasped if world.robot.gripper_opening() > 0.003 else None


# ------------------------------------------------------------------ base
def follow_base_path(world, path, *, allowed_contacts=(), phase: str = "") -> ExecutionResult:
    """Drive the holonomic base through (x, y, yaw) waypoints.

    The base is moved kinematically waypoint by waypoint (the held object follows its
    constraint pose); overlaps with anything not allowed stop the base (COLLISION).
    Base slip (faults) ends the motion short of the goal (STOPPED_SHORT, with the
    shortfall in ``details``). ``phase`` says what the motion is for (e.g.
    ``"local_approach"``; "" for none): a contact stop (faults) at that phase stops the
    base as an overlap does (COLLISION).
    """
    world.begin_action()
    start = world.time
    robot = world.robot
    if not robot.base_joints:
        return ExecutionResult(ExecutionStatus.INVALID, "base", message=f"{robot.model} has a fixed base")
    path = [np.asarray(w, float) for w in path]
    if not path or any(w.shape != (3,) for w in path):
        return ExecutionResult(ExecutionStatus.INVALID, "base", message="expected a list of (x, y, yaw)")
    waypoints = _base_waypoints([robot.base_configuration()] + path)
    shortfall = world.injector.base_shortfall()
    waypoints = _cut_short(waypoints, shortfall) if shortfall > 0 else waypoints
    obstacles = world.obstacle_bodies(exclude=[n for n in allowed_contacts] + ([world.grasped] if world.grasped else []))
    # as for the arm: an overlap already there at the start (a carried item against the
    # shelf the base leaves) is tolerated while it lasts, for LINGER_WAYPOINTS at most
    lingering = set(_overlaps(world, obstacles))
    stop = world.injector.contact_stop(phase)       # faults: a stop on contact at this phase
    stop_at = min(stop["after_waypoints"], len(waypoints)) - 1 if stop else None
    previous = robot.base_configuration()
    for index, (x, y, yaw) in enumerate(waypoints):
        robot.set_base_pose(x, y, yaw)
        world.note_base_travel(float(np.hypot(x - previous[0], y - previous[1])))  # the battery's odometry
        previous = (x, y)
        _carry_held(world)
        hits, lingering = _beyond_lingering(_overlaps(world, obstacles), lingering, index)
        injected = {}
        if not hits and index == stop_at:
            hits, injected = [stop["contact"]], {"injected": {"fault": "contact_stop", **stop}}
        if hits:
            return ExecutionResult(ExecutionStatus.COLLISION, "base", contacts=tuple(hits), held=world.held_object(),
                                   duration_s=world.time - start, message=f"base stopped on contact with {', '.join(hits)}",
                                   details={"waypoint": index, "of": len(waypoints), **injected})
        world.step(1)
    status = ExecutionStatus.STOPPED_SHORT if shortfall > 0.005 else ExecutionStatus.SUCCEEDED
    return ExecutionResult(status, "base", held=world.held_object(), duration_s=world.time - start,
                           details={"shortfall_m": shortfall, "final": tuple(robot.base_configuration())})


def _base_waypoints(configurations) -> list[np.ndarray]:
    result = []
    for a, b in zip(configurations, configurations[1:]):
        delta = b - a
        delta[2] = (delta[2] + np.pi) % (2 * np.pi) - np.pi
        count = max(1, int(np.ceil(max(np.hypot(delta[0], delta[1]) / BASE_STEP_M, abs(delta[2]) / BASE_STEP_RAD))))
        result += [a + delta * (k / count) for k in range(1, count + 1)]
    return result


def _cut_short(waypoints, shortfall: float) -> list[np.ndarray]:
    """Drop the end of the path so the base stops ``shortfall`` metres (of travel) early."""
    goal = waypoints[-1]
    travelled_back = 0.0
    for index in range(len(waypoints) - 1, 0, -1):
        step = float(np.hypot(*(waypoints[index][:2] - waypoints[index - 1][:2])))
        if travelled_back + step >= shortfall:
            fraction = (shortfall - travelled_back) / step if step > 0 else 0.0
            end = waypoints[index] + (waypoints[index - 1] - waypoints[index]) * fraction
            end[2] = goal[2]
            return waypoints[:index] + [end]
        travelled_back += step
    return waypoints[:1]


def _carry_held(world) -> None:
    if world.grasped is None:
        return
    pose = _hand_com_pose(world).compose(world.hand_from_object)
    p.resetBasePositionAndOrientation(world.body_of(world.grasped), pose.position, pose.orientation,
                                      physicsClientId=world.client)


def _overlaps(world, obstacles) -> list[str]:
    robot_bodies = [world.robot.body] + ([world.body_of(world.grasped)] if world.grasped else [])
    hits = set()
    for body in robot_bodies:
        for other in obstacles:
            points = p.getClosestPoints(body, other, 0.0, physicsClientId=world.client)
            if any(pt[8] < -0.0005 for pt in points):
                hits.add(world.name_of(other))
    return sorted(hits)
