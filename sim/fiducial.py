"""Fiducial markers: the ArUco texture a dock carries, and finding it in a camera image.

Perception, beside ``sim.perception`` (docs/design.md: a new perception step takes the
rendered image, never the simulator's state): ``MarkerCamera.observe`` renders the robot's
camera, runs OpenCV's ArUco detector (``cv2.aruco``) on the image and recovers the marker's
pose from its four corners and the camera intrinsics (``cv2.solvePnP``, IPPE for squares).
The answer is in the robot's base frame, through the camera pose the robot knows from its own
joints: the dock's pose in the simulator is never read.

The marker is drawn on a textured quad (``marker_plate``) whose texture coordinates are set so
the marker reads the right way round from in front of the dock (a PyBullet box maps a texture
onto its faces mirrored or stretched, and a mirrored ArUco marker does not decode).
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import cv2
import numpy as np
import pybullet as p

from core.geometry import Pose, pose_from_matrix
from sim.scene.power import QUIET_CELLS, marker_cells, plate_side  # noqa: F401  (plate_side: re-exported)

#: scene name of a dictionary (``sim.dock.MARKER_DICTIONARIES``) -> its OpenCV constant
DICTIONARIES = {"4x4_50": cv2.aruco.DICT_4X4_50, "4x4_100": cv2.aruco.DICT_4X4_100,
                "5x5_50": cv2.aruco.DICT_5X5_50, "6x6_50": cv2.aruco.DICT_6X6_50}
CELL_PIXELS = 40


@lru_cache(maxsize=None)
def marker_texture(marker_id: int, dictionary: str) -> str:
    """Write (once per process) the marker with its quiet zone as a PNG; returns its path."""
    cells = marker_cells(dictionary)
    inner = cv2.aruco.generateImageMarker(cv2.aruco.getPredefinedDictionary(DICTIONARIES[dictionary]),
                                          int(marker_id), cells * CELL_PIXELS)
    quiet = QUIET_CELLS * CELL_PIXELS
    image = np.full((inner.shape[0] + 2 * quiet, inner.shape[1] + 2 * quiet), 255, np.uint8)
    image[quiet:quiet + inner.shape[0], quiet:quiet + inner.shape[1]] = inner
    path = Path(tempfile.mkdtemp(prefix="knowplan_marker_")) / f"aruco_{dictionary}_{marker_id}.png"
    cv2.imwrite(str(path), cv2.cvtColor(image, cv2.COLOR_GRAY2BGR))
    return str(path)


def marker_plate(client: int, world_from_plate: Pose, side_m: float, texture_path: str) -> int:
    """A visual-only square in the plate's local y-z plane, facing its +x, with the texture.

    Both windings are given so the renderer draws it whatever its culling; the texture's u
    runs along -y, so seen from +x (looking along -x) the image is not mirrored."""
    h = side_m / 2.0
    vertices = [[0.0, h, -h], [0.0, -h, -h], [0.0, -h, h], [0.0, h, h]]
    uvs = [[1.0, 0.0], [0.0, 0.0], [0.0, 1.0], [1.0, 1.0]]
    indices = [0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2]
    visual = p.createVisualShape(p.GEOM_MESH, vertices=vertices, indices=indices, uvs=uvs,
                                 normals=[[1.0, 0.0, 0.0]] * 4, physicsClientId=client)
    body = p.createMultiBody(0, -1, visual, list(world_from_plate.position), list(world_from_plate.orientation),
                             physicsClientId=client)
    texture = p.loadTexture(texture_path, physicsClientId=client)
    p.changeVisualShape(body, -1, textureUniqueId=texture, rgbaColor=[1, 1, 1, 1], physicsClientId=client)
    return body


@dataclass(frozen=True)
class MarkerSighting:
    """One marker seen in one image: its pose in the robot's base frame (z out of its face)."""

    marker_id: int
    base_from_marker: Pose
    pixels: float  # the marker's mean side in the image (how well it was seen)
    time: float


def intrinsics(width: int, height: int, fov_deg: float) -> np.ndarray:
    """The pinhole matrix of PyBullet's projection (vertical field of view, square pixels)."""
    focal = (height / 2.0) / math.tan(math.radians(fov_deg) / 2.0)
    return np.array([[focal, 0.0, width / 2.0], [0.0, focal, height / 2.0], [0.0, 0.0, 1.0]])


#: the robot's camera frame (x viewing, z up) from OpenCV's optical frame (x right, y down, z viewing)
CAMERA_FROM_OPTICAL = np.array([[0.0, 0.0, 1.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0],
                                [0.0, 0.0, 0.0, 1.0]])


def detect_marker(gray: np.ndarray, camera_matrix: np.ndarray, marker_id: int, size_m: float,
                  dictionary: str) -> tuple[np.ndarray, float] | None:
    """``optical_from_marker`` (4x4) and the marker's side in pixels, or None when not seen."""
    detector = cv2.aruco.ArucoDetector(cv2.aruco.getPredefinedDictionary(DICTIONARIES[dictionary]),
                                       cv2.aruco.DetectorParameters())
    corners, ids, _ = detector.detectMarkers(gray)
    if ids is None:
        return None
    for found, marker in zip(corners, ids.ravel()):
        if int(marker) != int(marker_id):
            continue
        h = size_m / 2.0  # top-left, top-right, bottom-right, bottom-left: x right, y up, z out of the face
        model = np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])
        image = found.reshape(4, 2).astype(np.float64)
        ok, rvec, tvec = cv2.solvePnP(model, image, camera_matrix, None, flags=cv2.SOLVEPNP_IPPE_SQUARE)
        if not ok:
            return None
        matrix = np.eye(4)
        matrix[:3, :3], _ = cv2.Rodrigues(rvec)
        matrix[:3, 3] = tvec.ravel()
        side = float(np.mean(np.linalg.norm(image - np.roll(image, 1, axis=0), axis=1)))
        return matrix, side
    return None


class MarkerCamera:
    """The robot's head camera as a marker sensor (``tmi.interfaces.MarkerSensor``)."""

    def __init__(self, world, *, width: int = 640, height: int = 480):
        self.world = world
        self.width, self.height = int(width), int(height)
        self.frames = 0  # images rendered (the work the servo spent looking)

    def observe(self, marker_id: int, size_m: float, dictionary: str = "4x4_50") -> MarkerSighting | None:
        robot = self.world.robot
        view, projection = robot.camera_matrices(self.width, self.height)
        _, _, rgba, _, _ = p.getCameraImage(self.width, self.height, view, projection,
                                            renderer=p.ER_TINY_RENDERER, physicsClientId=self.world.client)
        self.frames += 1
        rgb = np.asarray(rgba, np.uint8).reshape(self.height, self.width, 4)[:, :, :3]
        found = detect_marker(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY),
                              intrinsics(self.width, self.height, robot.camera_fov_deg), marker_id, size_m, dictionary)
        if found is None:
            return None
        optical_from_marker, side = found
        base_from_camera = robot.base_pose().inverse().compose(robot.camera_pose())  # the robot's own joints
        base_from_marker = base_from_camera.matrix() @ CAMERA_FROM_OPTICAL @ optical_from_marker
        return MarkerSighting(int(marker_id), pose_from_matrix(base_from_marker), side, self.world.time)
