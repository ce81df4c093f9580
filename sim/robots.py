"""The two robot models of the simulator: ``mobile_panda`` and ``fixed_panda``.

Both are the Franka Panda of ``pybullet_data`` (7 arm joints, two fingers). Its links
are copied at run time into the base templates in ``sim/robots/*.urdf`` with absolute
mesh paths, so the URDF loads from any working directory and the arm is one body
with its base: base, arm and held object are planned and collision-checked together.

Frames (see docs/INTERFACES.md):

- ``ee_link`` is ``panda_grasptarget``: the grasp centre between the fingertips,
  0.105 m in front of the hand. Its z axis is the approach direction, its y axis the
  direction in which the fingers close.
- The camera frame (``camera_pose()``): x = viewing direction, z = image up.
"""

from __future__ import annotations

import math
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np
import pybullet as p
import pybullet_data

from core.errors import SceneError
from core.geometry import Pose, quaternion_from_rotation

ROBOTS_DIR = Path(__file__).resolve().parent / "robots"
PANDA_URDF = Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"
ROBOT_MODELS = ("mobile_panda", "fixed_panda")

ARM_JOINT_NAMES = tuple(f"panda_joint{i}" for i in range(1, 8))
FINGER_JOINT_NAMES = ("panda_finger_joint1", "panda_finger_joint2")
BASE_JOINT_NAMES = ("base_x", "base_y", "base_yaw")
EE_LINK_NAME = "panda_grasptarget"
HAND_LINK_NAME = "panda_hand"

#: Arm folded within the base footprint (x -0.30..0.34, top about 1.34 m on the mobile base):
#: clear of shelves when the base drives up to them; the side-mounted head camera sees past it.
READY_CONFIGURATION = (0.0, -1.7, 0.0, -3.0, 0.0, 1.5, 0.785)


def panda_links_xml() -> str:
    """The links and joints of the pybullet_data Panda, mesh paths made absolute."""
    text = PANDA_URDF.read_text()
    body = text[text.index(">", text.index("<robot")) + 1 : text.rindex("</robot>")]
    mesh_dir = (PANDA_URDF.parent / "meshes").as_posix()
    return body.replace("package://meshes", mesh_dir)


@lru_cache(maxsize=None)
def urdf_path(model: str) -> str:
    """Write (once per process) the complete URDF of ``model`` into a temp dir."""
    if model not in ROBOT_MODELS:
        raise SceneError(f"Unknown robot model {model!r}; known: {', '.join(ROBOT_MODELS)}")
    template = (ROBOTS_DIR / f"{model}.urdf").read_text()
    urdf = template.replace("<!-- PANDA_ARM -->", panda_links_xml())
    directory = Path(tempfile.mkdtemp(prefix="knowplan_robot_"))
    path = directory / f"{model}.urdf"
    path.write_text(urdf)
    return str(path)


class Robot:
    """A Panda in one PyBullet client: joints, frames, gripper and camera.

    The robot is kinematic for planning (``set_*`` reset joint states directly);
    ``sim.execution`` drives it with position control while physics steps.
    """

    max_opening = 0.08
    camera_fov_deg = 60.0
    camera_near = 0.05
    camera_far = 6.0

    def __init__(self, client: int, model: str = "mobile_panda", *, base=(0.0, 0.0, 0.0),
                 robot_id: str = "robot_1", hand_id: str = "hand_1"):
        self.client = client
        self.model = model
        self.id = robot_id
        self.hand_id = hand_id
        self.body = p.loadURDF(urdf_path(model), useFixedBase=True, physicsClientId=client)
        self._joint_index = {}
        self._link_index = {}
        for index in range(p.getNumJoints(self.body, physicsClientId=client)):
            info = p.getJointInfo(self.body, index, physicsClientId=client)
            self._joint_index[info[1].decode()] = index
            self._link_index[info[12].decode()] = index
        self.arm_joints = tuple(self._joint_index[name] for name in ARM_JOINT_NAMES)
        self.finger_joints = tuple(self._joint_index[name] for name in FINGER_JOINT_NAMES)
        self.base_joints = tuple(self._joint_index[name] for name in BASE_JOINT_NAMES) if model == "mobile_panda" else ()
        self.ee_link = self._link_index[EE_LINK_NAME]
        self.hand_link = self._link_index[HAND_LINK_NAME]
        self.head_joints = (self._joint_index["head_pan"], self._joint_index["head_tilt"]) if model == "mobile_panda" else ()
        self.camera_link = self._link_index["head_link"] if model == "mobile_panda" else None
        self.radius = 0.36 if model == "mobile_panda" else 0.15
        self.ready_configuration = READY_CONFIGURATION
        # fixed robots: an RGB-D sensor on a bracket at the front of the post (post frame):
        # 0.30 m above the arm base and 0.10 m ahead of it, below and in front of the folded
        # hand (READY_CONFIGURATION), so the arm is out of its view and it sees the tabletop
        # nearly level (the back row stays hidden behind tall items in front, Figure 12b)
        self._fixed_camera_offset = np.array([0.10, 0.0, 1.02])
        self._fixed_camera_target = None
        self._set_finger_friction()
        self.set_base_pose(*base)
        self.set_arm_configuration(self.ready_configuration)
        self.set_gripper(self.max_opening)
        self.point_camera_at(self._default_look_point())

    # ----------------------------------------------------------------- joints
    def link_index(self, name: str) -> int:
        """Link index by URDF link name (raises KeyError naming the known links)."""
        if name not in self._link_index:
            raise KeyError(f"Unknown link {name!r}; known: {', '.join(sorted(self._link_index))}")
        return self._link_index[name]

    def arm_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) position limits of the 7 arm joints."""
        infos = [p.getJointInfo(self.body, j, physicsClientId=self.client) for j in self.arm_joints]
        return np.array([i[8] for i in infos]), np.array([i[9] for i in infos])

    def arm_configuration(self) -> np.ndarray:
        states = p.getJointStates(self.body, self.arm_joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def set_arm_configuration(self, q) -> None:
        """Teleport the arm (no physics); also resets the position-control targets."""
        q = np.asarray(q, float)
        if q.shape != (7,):
            raise ValueError(f"arm configuration: expected 7 values, got {q.tolist()}")
        for joint, value in zip(self.arm_joints, q):
            p.resetJointState(self.body, joint, float(value), physicsClientId=self.client)
        self._hold_joints(self.arm_joints, q)

    def set_gripper(self, opening: float) -> None:
        """Teleport the fingers to ``opening`` metres between them."""
        half = float(np.clip(opening, 0.0, self.max_opening)) / 2.0
        for joint in self.finger_joints:
            p.resetJointState(self.body, joint, half, physicsClientId=self.client)
        self._hold_joints(self.finger_joints, [half, half])

    def gripper_opening(self) -> float:
        states = p.getJointStates(self.body, self.finger_joints, physicsClientId=self.client)
        return float(sum(s[0] for s in states))

    def _hold_joints(self, joints, values) -> None:
        p.setJointMotorControlArray(self.body, list(joints), p.POSITION_CONTROL,
                                    targetPositions=[float(v) for v in values],
                                    forces=[200.0] * len(joints), physicsClientId=self.client)

    def _set_finger_friction(self) -> None:
        """High finger friction so a friction grasp also holds before the constraint is made.

        The URDF's ``friction_anchor`` is switched off: with it a finger that merely
        touches a released box (an off-centre grasp) keeps hold of it, and the open hand
        drags the box along as it backs out."""
        for joint in self.finger_joints:
            p.changeDynamics(self.body, joint, lateralFriction=1.5, frictionAnchor=0, physicsClientId=self.client)

    # ------------------------------------------------------------------- base
    def base_pose(self) -> Pose:
        """Pose of the base frame on the floor (z = 0)."""
        if self.base_joints:
            x, y, yaw = (s[0] for s in p.getJointStates(self.body, self.base_joints, physicsClientId=self.client))
            return Pose.from_xyz_yaw(x, y, 0.0, yaw)
        position, orientation = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        # PyBullet reports the base's inertial frame; the base frame is that minus its local offset
        inertial = Pose(tuple(position), tuple(orientation))
        return inertial.compose(self._inertial_offset().inverse()) if self._has_inertial_offset() else inertial

    def base_configuration(self) -> np.ndarray:
        """(x, y, yaw) of the base."""
        pose = self.base_pose()
        return np.array([pose.position[0], pose.position[1], pose.yaw])

    def set_base_pose(self, x: float, y: float, yaw: float) -> None:
        """Teleport the base (mobile: the three base joints; fixed: the body)."""
        if self.base_joints:
            for joint, value in zip(self.base_joints, (x, y, yaw)):
                p.resetJointState(self.body, joint, float(value), physicsClientId=self.client)
            self._hold_joints(self.base_joints, (x, y, yaw))
        else:
            # PyBullet places the base's inertial frame: add its local offset so the link frame is at (x, y, 0)
            frame = Pose.from_xyz_yaw(x, y, 0.0, yaw).compose(self._inertial_offset())
            p.resetBasePositionAndOrientation(self.body, frame.position, frame.orientation,
                                              physicsClientId=self.client)

    def _inertial_offset(self) -> Pose:
        info = p.getDynamicsInfo(self.body, -1, physicsClientId=self.client)
        return Pose(tuple(info[3]), tuple(info[4]))

    def _has_inertial_offset(self) -> bool:
        offset = self._inertial_offset()
        return bool(np.linalg.norm(offset.position) > 1e-9 or abs(abs(offset.orientation[3]) - 1.0) > 1e-9)

    @property
    def mobile(self) -> bool:
        """Whether the base can move (``mobile_panda``); a fixed arm sees from one viewpoint."""
        return bool(self.base_joints)

    # ----------------------------------------------------------------- frames
    def link_pose(self, link: int) -> Pose:
        state = p.getLinkState(self.body, link, computeForwardKinematics=True, physicsClientId=self.client)
        return Pose(tuple(state[4]), tuple(state[5]))

    def ee_pose(self) -> Pose:
        """World pose of the grasp centre (z = approach, y = finger closing direction)."""
        return self.link_pose(self.ee_link)

    def shoulder_height(self) -> float:
        """World z of joint 2 (the shoulder), which sets the reachable shelf band."""
        return self.link_pose(self._link_index["panda_link2"]).position[2]

    # ----------------------------------------------------------------- camera
    def _default_look_point(self):
        """A point 1 m ahead of the robot at 0.8 m height (mobile) or on the table (fixed)."""
        base = self.base_pose()
        return base.transform_point((1.0, 0.0, 0.8) if self.base_joints else (0.45, 0.0, 0.72))

    def camera_pose(self) -> Pose:
        """World pose of the camera: x = viewing direction, z = image up."""
        if self.camera_link is not None:
            return self.link_pose(self.camera_link)
        eye = self.base_pose().transform_point(self._fixed_camera_offset)
        return Pose(tuple(float(v) for v in eye), _look_quaternion(eye, self._fixed_camera_target))

    def point_camera_at(self, point) -> None:
        """Turn the camera to look at a world point.

        The mobile robot turns its head (pan about the mast, tilt about the head's y);
        the fixed robot's sensor is a pan/tilt unit without geometry above the arm.
        """
        point = np.asarray(point, float)
        if self.camera_link is None:
            self._fixed_camera_target = point
            return
        pan_joint, tilt_joint = self.head_joints
        base = self.base_pose()
        pan_origin = self.link_pose(self._link_index["head_pan_link"]).position
        local = base.inverse().transform_point(point)
        local_origin = base.inverse().transform_point(pan_origin)
        dx, dy, dz = local - local_origin
        pan = math.atan2(dy, dx)
        tilt_origin_height = 0.05
        tilt = math.atan2(-(dz - tilt_origin_height), math.hypot(dx, dy))
        for joint, value in ((pan_joint, pan), (tilt_joint, tilt)):
            info = p.getJointInfo(self.body, joint, physicsClientId=self.client)
            value = float(np.clip(value, info[8], info[9]))
            p.resetJointState(self.body, joint, value, physicsClientId=self.client)
            self._hold_joints((joint,), (value,))

    def camera_matrices(self, width: int, height: int):
        """(view, projection) matrices for ``getCameraImage`` from the camera pose."""
        pose = self.camera_pose()
        rotation = pose.matrix()[:3, :3]
        eye = np.asarray(pose.position)
        forward, up = rotation[:, 0], rotation[:, 2]
        view = p.computeViewMatrix(eye.tolist(), (eye + forward).tolist(), up.tolist(), physicsClientId=self.client)
        projection = p.computeProjectionMatrixFOV(self.camera_fov_deg, width / height, self.camera_near,
                                                  self.camera_far, physicsClientId=self.client)
        return view, projection


def _look_quaternion(eye, target):
    """Orientation whose x axis points from eye to target with z as close to up as possible."""
    eye = np.asarray(eye, float)
    target = eye + np.array([1.0, 0.0, -0.5]) if target is None else np.asarray(target, float)
    forward = target - eye
    forward /= np.linalg.norm(forward)
    left = np.cross([0.0, 0.0, 1.0], forward)
    if np.linalg.norm(left) < 1e-9:
        left = np.array([0.0, 1.0, 0.0])
    left /= np.linalg.norm(left)
    up = np.cross(forward, left)
    return quaternion_from_rotation(np.column_stack([forward, left, up]))


def robot_names() -> tuple[str, ...]:
    return ROBOT_MODELS

