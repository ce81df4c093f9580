"""The open hand as a volume, for checking a slot or a drop point against its neighbours:
points sampling the fingers and the hand body, and which boxes they fall in."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable

import numpy as np

from core.geometry import Pose


@dataclass(frozen=True)
class HandShape:
    """The open hand, as slots and drop points are checked against their neighbours: two
    fingers ``opening`` apart reaching ``finger_depth`` from the tips (the end-effector
    frame) back to the palm, and the hand body behind the palm. Hand frame: z along the
    approach, y across the fingers."""

    opening: float
    finger_depth: float
    finger_half_width: float
    half_width: float
    length: float
    half_thickness: float

    def points(self, world_from_ee: Pose) -> np.ndarray:
        """World points sampling the fingers' and the hand body's volume (spacing below 5 cm)."""
        local = []
        finger_y = 0.5 * self.opening + self.finger_half_width
        for y in (-finger_y, finger_y):
            for z in np.linspace(-self.finger_depth, 0.0, 4):
                local += [(x, y, z) for x in (-self.finger_half_width, self.finger_half_width)]
        for y in np.linspace(-self.half_width, self.half_width, 5):
            for z in np.linspace(-self.finger_depth - self.length, -self.finger_depth, 3):
                local += [(x, y, z) for x in (-self.half_thickness, 0.0, self.half_thickness)]
        matrix = world_from_ee.matrix()
        return np.asarray(local) @ matrix[:3, :3].T + matrix[:3, 3]


def boxes_hit(points: np.ndarray, boxes: Iterable[tuple[Pose, Any]], margin: float = 0.0) -> list[int]:
    """Indices of the ``boxes`` (centre pose, full size) that one of ``points`` lies in,
    each box grown by ``margin``."""
    hit = []
    for index, (pose, size) in enumerate(boxes):
        matrix = pose.matrix()
        local = (np.asarray(points) - matrix[:3, 3]) @ matrix[:3, :3]
        half = 0.5 * np.asarray(size, float) + margin
        if np.any(np.all(np.abs(local) <= half, axis=1)):
            hit.append(index)
    return hit
