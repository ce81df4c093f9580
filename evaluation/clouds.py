"""Purpose-built point clouds for the recogniser tests: surfaces of boxes, sampled evenly.

A shape is a list of boxes (centre, full size) in its own frame, placed by a yaw and a
position; the cloud is their faces (points inside another box of the same shape dropped),
with optional Gaussian noise. The same box lists build the simulator bodies
(``evaluation.demos``), so the tests and the demonstrations see the same shapes.
"""

from __future__ import annotations

import numpy as np

Box = tuple[tuple[float, float, float], tuple[float, float, float]]


def box_surface(centre, size, spacing: float, rng: np.random.Generator) -> np.ndarray:
    """Points on the six faces of an axis-aligned box, about ``spacing`` apart."""
    centre, size = np.asarray(centre, float), np.asarray(size, float)
    parts = []
    for axis in range(3):
        others = [a for a in range(3) if a != axis]
        count = max(4, int(size[others[0]] * size[others[1]] / spacing ** 2))
        for side in (-0.5, 0.5):
            face = rng.uniform(-0.5, 0.5, (count, 3)) * size
            face[:, axis] = side * size[axis]
            parts.append(centre + face)
    return np.concatenate(parts)


def shape_cloud(boxes: list[Box], *, position=(0.0, 0.0, 0.0), yaw: float = 0.0, spacing: float = 0.004,
                noise_m: float = 0.0, seed: int = 0) -> np.ndarray:
    """The outer faces of a compound of boxes, turned by ``yaw`` and moved to ``position``."""
    rng = np.random.default_rng(seed)
    points = []
    for index, (centre, size) in enumerate(boxes):
        part = box_surface(centre, size, spacing, rng)
        for other, (c2, s2) in enumerate(boxes):
            if other != index:
                part = part[~np.all(np.abs(part - np.asarray(c2)) < np.asarray(s2) / 2 - 1e-4, axis=1)]
        points.append(part)
    cloud = np.concatenate(points)
    c, s = np.cos(yaw), np.sin(yaw)
    cloud = cloud @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]).T + np.asarray(position, float)
    return cloud + rng.normal(0.0, noise_m, cloud.shape) if noise_m > 0 else cloud


def plane_cloud(size=(0.8, 0.8), z: float = 0.0, spacing: float = 0.004, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    count = int(size[0] * size[1] / spacing ** 2)
    xy = rng.uniform(-0.5, 0.5, (count, 2)) * np.asarray(size)
    return np.column_stack([xy, np.full(count, z)])


# ---- shapes, each in its own frame with its bottom at z = 0
def solid_box(sx: float, sy: float, sz: float) -> list[Box]:
    return [((0.0, 0.0, sz / 2), (sx, sy, sz))]


def square_ring(outer: float = 0.1, bar: float = 0.012, thickness: float = 0.01) -> list[Box]:
    """An upright square frame (in the x-z plane) with an aperture ``outer - 2 bar`` wide."""
    half = outer / 2
    return [((0.0, 0.0, bar / 2), (outer, thickness, bar)),
            ((0.0, 0.0, outer - bar / 2), (outer, thickness, bar)),
            ((-half + bar / 2, 0.0, half), (bar, thickness, outer - 2 * bar)),
            ((half - bar / 2, 0.0, half), (bar, thickness, outer - 2 * bar))]


def hanger_frame(width: float = 0.16, height: float = 0.08, bar: float = 0.012, thickness: float = 0.01) -> list[Box]:
    """A clothes-hanger-like frame: a bottom bar, two short sides and a top hook loop."""
    hook = 0.05
    return [((0.0, 0.0, bar / 2), (width, thickness, bar)),
            ((-width / 2 + bar / 2, 0.0, height / 2), (bar, thickness, height)),
            ((width / 2 - bar / 2, 0.0, height / 2), (bar, thickness, height)),
            ((0.0, 0.0, height - bar / 2), (width, thickness, bar)),
            ((-hook / 2 + bar / 2, 0.0, height + hook / 2), (bar, thickness, hook)),
            ((hook / 2 - bar / 2, 0.0, height + hook / 2), (bar, thickness, hook)),
            ((0.0, 0.0, height + hook - bar / 2), (hook, thickness, bar))]


def mug(diameter: float = 0.08, height: float = 0.09, wall: float = 0.008, handle: float = 0.045) -> list[Box]:
    """A square 'mug' of boxes: floor, four walls (open top) and a looped handle on its +x side."""
    half, bar = diameter / 2, 0.01
    return [((0.0, 0.0, wall / 2), (diameter, diameter, wall)),
            ((half - wall / 2, 0.0, height / 2), (wall, diameter, height)),
            ((-half + wall / 2, 0.0, height / 2), (wall, diameter, height)),
            ((0.0, half - wall / 2, height / 2), (diameter - 2 * wall, wall, height)),
            ((0.0, -half + wall / 2, height / 2), (diameter - 2 * wall, wall, height)),
            ((half + handle / 2, 0.0, height - 0.02), (handle, bar, bar)),
            ((half + handle / 2, 0.0, 0.02), (handle, bar, bar)),
            ((half + handle - bar / 2, 0.0, height / 2), (bar, bar, height - 0.03))]


def peg_rail(width: float = 0.36, height: float = 0.3, pegs: int = 3, peg_length: float = 0.08,
             peg_z: float = 0.26, bottom: float | None = None, peg_w: float = 0.012) -> list[Box]:
    """A board standing on a foot, with horizontal pegs sticking out along +x near its top;
    ``bottom``: no foot, the board spans ``bottom``..``height`` (a strip mounted on a wall)."""
    board_t, foot_h = 0.02, 0.015
    if bottom is None:
        boxes: list[Box] = [((0.0, 0.0, foot_h / 2), (0.16, width, foot_h)),
                            ((0.0, 0.0, foot_h + (height - foot_h) / 2), (board_t, width, height - foot_h))]
    else:
        boxes = [((0.0, 0.0, (bottom + height) / 2), (board_t, width, height - bottom))]
    for n in range(pegs):
        y = (n - (pegs - 1) / 2) * width / pegs
        boxes.append(((board_t / 2 + peg_length / 2, y, peg_z), (peg_length, peg_w, peg_w)))
        boxes.append(((board_t / 2 + peg_length - 0.004, y, peg_z + 0.012), (0.008, peg_w, 0.014)))  # tip stop
    return boxes
