"""Random floor plans: furniture footprints in a square room, each with a free aisle.

Every piece of furniture keeps a clear zone in front of its front (local +x) face, so
the mobile base can stand there (``AISLE_M`` deep, a little wider than the furniture);
no footprint overlaps another's footprint or clear zone. Fronts face any of the four
directions. Rejection sampling with the world's generator: reproducible from the seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.generate.common import GeneratorError
from sim.scene.checks import rectangles_overlap

#: free depth in front of each front face (the base stands there)
AISLE_M = 1.6
#: kept between footprints, and on each side of a clear zone
GAP_M = 0.25
YAWS = (0.0, 0.5 * math.pi, math.pi, -0.5 * math.pi)


@dataclass(frozen=True)
class Spot:
    """Where one piece of furniture stands: its floor centre and yaw."""

    x: float
    y: float
    yaw: float

    def pose(self) -> dict:
        return {"x": self.x, "y": self.y, "yaw": round(self.yaw, 7)}


def rectangle(x: float, y: float, yaw: float, local: tuple[float, float, float, float]) -> np.ndarray:
    """Corners (4x2, world) of the local box (x_min, x_max, y_min, y_max) at (x, y, yaw)."""
    x0, x1, y0, y1 = local
    corners = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    c, s = math.cos(yaw), math.sin(yaw)
    return corners @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def footprint(spot: Spot, depth: float, width: float, pad: float = 0.0) -> np.ndarray:
    return rectangle(spot.x, spot.y, spot.yaw, (-depth / 2 - pad, depth / 2 + pad, -width / 2 - pad, width / 2 + pad))


def clear_zone(spot: Spot, depth: float, width: float) -> np.ndarray:
    """The aisle in front of the front face, where nothing else may stand."""
    return rectangle(spot.x, spot.y, spot.yaw, (depth / 2, depth / 2 + AISLE_M, -width / 2 - GAP_M, width / 2 + GAP_M))


def place_all(rng: np.random.Generator, sizes: list[tuple[float, float]], *, room_m: float,
              tries: int = 300, restarts: int = 30) -> list[Spot]:
    """A spot for each (depth, width), in order, inside a ``room_m`` square centred on 0.

    Raises ``GeneratorError`` when the room is too small for them (after ``restarts``).
    """
    for _ in range(restarts):
        spots: list[Spot] = []
        for depth, width in sizes:
            spot = _place_one(rng, depth, width, spots, sizes, room_m, tries)
            if spot is None:
                break
            spots.append(spot)
        else:
            return spots
    raise GeneratorError(f"room_m: {len(sizes)} pieces of furniture with {AISLE_M} m aisles do not fit a "
                         f"{room_m} m room; expected a larger room or fewer pieces")


def _place_one(rng, depth, width, placed, sizes, room_m, tries) -> Spot | None:
    half = room_m / 2
    for _ in range(tries):
        yaw = YAWS[int(rng.integers(len(YAWS)))]
        spot = Spot(round(float(rng.uniform(-half, half)), 2), round(float(rng.uniform(-half, half)), 2), yaw)
        body, zone = footprint(spot, depth, width, GAP_M / 2), clear_zone(spot, depth, width)
        if not _inside(body, half) or not _inside(zone, half):
            continue
        if all(_apart(body, zone, other, *sizes[i]) for i, other in enumerate(placed)):
            return spot
    return None


def _inside(corners: np.ndarray, half: float) -> bool:
    return bool(np.all(np.abs(corners) <= half))


def _apart(body, zone, other: Spot, depth: float, width: float) -> bool:
    """Neither footprint touches the other or stands in the other's aisle."""
    other_body, other_zone = footprint(other, depth, width, GAP_M / 2), clear_zone(other, depth, width)
    return not (rectangles_overlap(body, other_body) or rectangles_overlap(body, other_zone)
                or rectangles_overlap(zone, other_body))
