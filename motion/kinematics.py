"""Forward kinematics of a PyBullet body's planned joints in numpy (read from PyBullet once).

The sphere model needs the pose of every link at thousands of configurations a second,
so PyBullet is asked once, at set-up: the world pose of each link frame and the axis of
each planned joint. From that, a link is rigid to one *frame*: the child frame of the
nearest planned joint above it (or the world, when no planned joint moves it). The
frames are chained in index order (PyBullet numbers a parent before its children):

    world_from_frame[k](q) = world_from_frame[parent(k)](q) @ parent_from_joint[k] @ motion_k(q_k)

``motion_k`` is a rotation about (revolute) or a translation along (prismatic) the joint
axis, given in the child link frame (URDF: the joint frame is the child link frame).
Joints that are not planned keep the value they had at set-up (fingers, head, base).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import pybullet as p

from core.errors import BackendError


def _matrix(position, orientation) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:3, :3] = np.asarray(p.getMatrixFromQuaternion(orientation), float).reshape(3, 3)
    matrix[:3, 3] = position
    return matrix


def _skew(axis: np.ndarray) -> np.ndarray:
    x, y, z = axis
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


class JointChain:
    """World poses of a body's link frames as a function of its planned joints.

    ``frame_of[link]``: the frame a link is rigid to (-1: the world); ``frame_from_link[link]``
    (4x4): the link frame in that frame. ``poses(q)`` gives the (N, F, 4, 4) world poses of
    the frames for N configurations (F = number of planned joints).
    """

    def __init__(self, client: int, body: int, joints: Sequence[int]):
        self.client, self.body = int(client), int(body)
        self.joints = [int(j) for j in joints]
        count = p.getNumJoints(self.body, physicsClientId=self.client)
        infos = [p.getJointInfo(self.body, j, physicsClientId=self.client) for j in range(count)]
        parent = [info[16] for info in infos]
        column = {joint: k for k, joint in enumerate(self.joints)}
        for joint in self.joints:
            if infos[joint][2] not in (p.JOINT_REVOLUTE, p.JOINT_PRISMATIC):
                raise BackendError(f"body {self.body}: joint {joint} ({infos[joint][1].decode()}): expected a revolute "
                                   f"or prismatic joint to plan over, got type {infos[joint][2]}")
        if sorted(self.joints) != self.joints:
            order = sorted(range(len(self.joints)), key=lambda k: self.joints[k])
            raise BackendError(f"joints {self.joints}: expected them in index order (parents first), e.g. "
                               f"{[self.joints[k] for k in order]}")
        self.frame_of = {-1: -1}
        for link in range(count):
            self.frame_of[link] = column[link] if link in column else self.frame_of[parent[link]]
        self.parent_frame = np.array([self.frame_of[parent[j]] for j in self.joints], int)
        self.axes = np.array([np.asarray(infos[j][13], float) / max(np.linalg.norm(infos[j][13]), 1e-12)
                              for j in self.joints])
        self.prismatic = np.array([infos[j][2] == p.JOINT_PRISMATIC for j in self.joints])
        q_now = np.array([s[0] for s in p.getJointStates(self.body, self.joints, physicsClientId=self.client)])
        world_from_link = {-1: _matrix(*p.getBasePositionAndOrientation(self.body, physicsClientId=self.client))}
        for link in range(count):
            state = p.getLinkState(self.body, link, computeForwardKinematics=True, physicsClientId=self.client)
            world_from_link[link] = _matrix(state[4], state[5])
        world_from_frame = [world_from_link[j] for j in self.joints]

        def frame_pose(frame):
            return np.eye(4) if frame == -1 else world_from_frame[frame]

        undo = self._motions(-q_now[None, :])[0]
        self.parent_from_joint = np.array([np.linalg.solve(frame_pose(self.parent_frame[k]), world_from_frame[k]) @ undo[k]
                                           for k in range(len(self.joints))])
        self.frame_from_link = {link: np.linalg.solve(frame_pose(self.frame_of[link]), world_from_link[link])
                                for link in world_from_link}
        self._skews = np.array([_skew(a) for a in self.axes])
        self._skews2 = self._skews @ self._skews

    def _motions(self, q: np.ndarray) -> np.ndarray:
        """(N, F, 4, 4) joint motions: Rodrigues' rotation about each axis, or a shift along it."""
        n, f = q.shape
        motion = np.zeros((n, f, 4, 4))
        motion[..., 3, 3] = 1.0
        revolute = np.where(self.prismatic, 0.0, q)[..., None, None]
        skews = getattr(self, "_skews", None)
        if skews is None:
            skews = np.array([_skew(a) for a in self.axes])
        motion[..., :3, :3] = np.eye(3) + np.sin(revolute) * skews + (1.0 - np.cos(revolute)) * (skews @ skews)
        motion[..., :3, 3] = np.where(self.prismatic, q, 0.0)[..., None] * self.axes
        return motion

    def poses(self, q) -> np.ndarray:
        """World poses (N, F, 4, 4) of the frames at configurations ``q`` (N, F) or (F,)."""
        q = np.atleast_2d(np.asarray(q, float))
        local = self.parent_from_joint @ self._motions(q)  # (N, F, 4, 4)
        poses = np.empty_like(local)
        for k, parent in enumerate(self.parent_frame):
            poses[:, k] = local[:, k] if parent == -1 else poses[:, parent] @ local[:, k]
        return poses

    def link_poses(self, q, links: Sequence[int]) -> np.ndarray:
        """World poses (N, len(links), 4, 4) of link frames (URDF frames, like ``getLinkState[4:6]``)."""
        frames = self.poses(q)
        out = []
        for link in links:
            frame = self.frame_of[link]
            base = np.broadcast_to(np.eye(4), (len(frames), 4, 4)) if frame == -1 else frames[:, frame]
            out.append(base @ self.frame_from_link[link])
        return np.stack(out, axis=1)
