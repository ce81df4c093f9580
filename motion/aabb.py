"""Axis-aligned bounding boxes of the collision checkers: ``(xmin, ymin, zmin, xmax, ymax,
zmax)`` tuples of plain floats (numpy's per-call overhead would dominate the checks)."""

from __future__ import annotations

from typing import Iterable

__all__ = ["AABB", "aabbs_overlap", "union_of", "grown_aabb"]

AABB = tuple[float, float, float, float, float, float]  # xmin, ymin, zmin, xmax, ymax, zmax


def aabbs_overlap(a: AABB, b: AABB) -> bool:
    """Do boxes ``a`` and ``b`` overlap (touching counts)? Plain-float comparisons: numpy's
    per-call overhead would dominate the check."""
    return a[0] <= b[3] and b[0] <= a[3] and a[1] <= b[4] and b[1] <= a[4] and a[2] <= b[5] and b[2] <= a[5]


def union_of(boxes: Iterable[AABB]) -> AABB:
    """The smallest box around every one of ``boxes``."""
    boxes = list(boxes)
    return (
        min(b[0] for b in boxes), min(b[1] for b in boxes), min(b[2] for b in boxes),
        max(b[3] for b in boxes), max(b[4] for b in boxes), max(b[5] for b in boxes),
    )


def grown_aabb(lo, hi, margin: float) -> AABB:
    """The box from corner ``lo`` to corner ``hi`` grown by ``margin`` on every side."""
    return (lo[0] - margin, lo[1] - margin, lo[2] - margin, hi[0] + margin, hi[1] + margin, hi[2] + margin)
