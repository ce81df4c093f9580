"""The room the arm needs to reach an item, and set-aside slots kept out of it.

A pick blocked by movable objects leaves behind the IK solutions those objects spoiled
(``IKAnswer.solution_qs``). Where the arm's links were in them is room the arm needs:
an object set aside for that item (a relocation) must not be put down there, or the next
pick is blocked by it again. The corridor in front of the item (``slots._outside_corridor``)
stands for the hand; a deep, low reach also swings the wrist (the Panda's link 6 and 7)
a hand's width or more to the side, which only the links' boxes show (seen: a juice
bottle set aside twice 13 and 23 cm beside the snack can it blocked, each time still in
the wrist's way, until the order was given up).
"""

from __future__ import annotations

import math
from typing import Callable, Iterable, Sequence

import numpy as np

__all__ = ["blocked_room", "outside_room", "ROOM_SOLUTIONS"]

#: at most this many spoiled IK solutions of one query give their links' boxes (a work
#: bound: each costs one forward kinematics, not a validity check)
ROOM_SOLUTIONS = 6


def blocked_room(answer, checker, names: Callable[[Iterable], Sequence[str]], movable: Callable[[str], bool],
                 ignore: Iterable[str] = ()) -> list[tuple]:
    """The link boxes of the IK solutions in ``answer`` that collided with movable objects
    only (the ones relocating them frees, as ``movable_blockers`` counts them)."""
    ignore = set(ignore)
    boxes: list[tuple] = []
    used = 0
    for hits, q in zip(getattr(answer, "solution_hits", ()), getattr(answer, "solution_qs", ())):
        hit = [n for n in names(hits) if n not in ignore]
        if not hit or not all(movable(n) for n in hit):
            continue
        boxes += checker.link_boxes(q)
        used += 1
        if used >= ROOM_SOLUTIONS:
            break
    return boxes


def outside_room(points: list[np.ndarray], size: Sequence[float], room: Sequence[tuple]) -> list[np.ndarray]:
    """The slot points (surface points: x, y, floor z) where an item of ``size``, standing
    at any yaw, keeps out of every box of ``room``; all of them when ``room`` is empty."""
    if not room or not points:
        return list(points)
    boxes = np.asarray(room, float)  # (B, 6): xmin, ymin, zmin, xmax, ymax, zmax
    radius = 0.5 * math.hypot(float(size[0]), float(size[1]))
    kept = []
    for point in points:
        low = np.array([point[0] - radius, point[1] - radius, point[2]])
        high = np.array([point[0] + radius, point[1] + radius, point[2] + float(size[2])])
        overlap = np.all(boxes[:, :3] < high, axis=1) & np.all(boxes[:, 3:] > low, axis=1)
        if not overlap.any():
            kept.append(point)
    return kept
