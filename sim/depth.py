"""Depth images with their camera matrices, for the point-cloud pipeline (``perception``).

``depth_views`` renders the robot's camera turned to each of ``look_points`` and the
scene's fixed cameras (``cameras:``; several viewpoints fill each other's hidden faces).
Each view is a ``DepthImage``: the OpenGL depth buffer and the view / projection matrices,
nothing else of the simulator. The robot filters itself out (its own pixels read as
"nothing seen", as a robot's self-filter does with its known link geometry), and the
depth gets Gaussian noise in metres (``noise_m``; default the scene's pose noise).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

DEFAULT_DEPTH_NOISE_M = 0.001


@dataclass(frozen=True)
class DepthImage:
    """One rendered depth image: buffer (h, w) in [0, 1], view and projection (column-major)."""

    depth: np.ndarray
    view: tuple
    projection: tuple


def depth_views(world, *, look_points=(), scene_cameras: bool = True, width: int = 320, height: int = 240,
                noise_m: float | None = None, seed: int = 0) -> list[DepthImage]:
    """The robot camera's view of each point in ``look_points``, then each scene camera's."""
    robot = world.robot
    rng = np.random.default_rng(seed)
    sigma = DEFAULT_DEPTH_NOISE_M if noise_m is None else noise_m
    sigma = world.faults.pose_noise_m or sigma
    views = []
    for point in look_points:
        robot.point_camera_at(point)
        view, projection = robot.camera_matrices(width, height)
        views.append(_render(world, view, projection, width, height, robot.camera_near, robot.camera_far, sigma, rng))
    if scene_cameras:
        for spec in world.scene.cameras.values():
            w, h = int(spec.width), int(spec.height)
            view = p.computeViewMatrix(list(spec.eye), list(spec.target), [0, 0, 1], physicsClientId=world.client)
            near, far = 0.05, 8.0
            projection = p.computeProjectionMatrixFOV(float(spec.fov), w / h, near, far, physicsClientId=world.client)
            views.append(_render(world, view, projection, w, h, near, far, sigma, rng))
    return views


def _render(world, view, projection, width, height, near, far, sigma, rng) -> DepthImage:
    _, _, _, depth, segmentation = p.getCameraImage(width, height, view, projection, renderer=p.ER_TINY_RENDERER,
                                                    physicsClientId=world.client)
    depth = np.asarray(depth, float).reshape(height, width)
    segmentation = np.asarray(segmentation).reshape(height, width)
    depth[segmentation == world.robot.body] = 1.0
    if sigma > 0:
        seen = depth < 1.0
        metres = far * near / (far - (far - near) * depth[seen])
        metres = metres + rng.normal(0.0, sigma, metres.shape)
        depth[seen] = np.clip((far - far * near / metres) / (far - near), 0.0, 1.0 - 1e-5)
    return DepthImage(depth, tuple(view), tuple(projection))


def workspace_bounds(furniture, *, level: int = 0, height_m: float = 0.5, margin_m: float = 0.02):
    """((x0, y0, z0), (x1, y1, z1)): the space above ``furniture``'s support ``level`` (its
    footprint, a priori known), from just under the level up ``height_m``: what the
    cameras' clouds are cropped to."""
    depth, width, _ = furniture.size
    corners = np.array([[sx * depth / 2, sy * width / 2] for sx in (-1, 1) for sy in (-1, 1)])
    c, s = np.cos(furniture.pose.yaw), np.sin(furniture.pose.yaw)
    world = corners @ np.array([[c, s], [-s, c]]) + np.array([furniture.pose.x, furniture.pose.y])
    top = float(furniture.levels[level])
    low = (*(world.min(axis=0) + margin_m), top - 0.02)
    high = (*(world.max(axis=0) - margin_m), top + height_m)
    return tuple(float(v) for v in low), tuple(float(v) for v in high)
