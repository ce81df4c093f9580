"""Arm paths cut into execution waypoints along their straight edges (``arm_waypoints``)."""

from __future__ import annotations

import numpy as np

__all__ = ["arm_waypoints"]


def _straight_runs(configurations, tolerance: float = 1e-7) -> list[tuple[int, int]]:
    """(first, last) vertex indices of the maximal runs of consecutive segments that go the
    same way (unit directions within ``tolerance``); a repeated vertex joins its run."""
    runs, first, direction = [], 0, None
    for index in range(1, len(configurations)):
        delta = configurations[index] - configurations[index - 1]
        length = float(np.linalg.norm(delta))
        if length == 0.0:
            continue
        unit = delta / length
        if direction is not None and float(np.linalg.norm(unit - direction)) >= tolerance:
            runs.append((first, index - 1))
            first = index - 1
        direction = unit
    runs.append((first, len(configurations) - 1))
    return runs


def arm_waypoints(configurations, max_step: float) -> tuple[list[np.ndarray], np.ndarray]:
    """(waypoints, reached): the path through ``configurations`` (start included) cut into
    waypoints no more than ``max_step`` apart (infinity norm), start excluded, and for every
    vertex after the start how many waypoints it takes to reach it.

    A planned path comes densely interpolated (``motion.arm.planner.interpolate``: states
    0.05 rad apart in the Euclidean norm) along a few straight edges; cutting each short
    piece on its own rounds every piece up to whole steps (a 0.031 rad piece became two
    of 0.0155), so the arm crawled through a third of its waypoints (the demo: 4,560 arm
    waypoints where 3,004 follow the same edges). The pieces of one straight edge are cut
    as that edge: the same geometric path, every corner a waypoint, the same top speed."""
    configurations = [np.asarray(q, float) for q in configurations]
    waypoints: list[np.ndarray] = []
    reached = np.zeros(max(0, len(configurations) - 1), dtype=int)
    for first, last in _straight_runs(configurations):
        a, b = configurations[first], configurations[last]
        count = max(1, int(np.ceil(np.max(np.abs(b - a)) / max_step)))
        span = float(np.linalg.norm(b - a))
        for vertex in range(first + 1, last + 1):   # the waypoint at or just past each vertex
            along = float(np.linalg.norm(configurations[vertex] - a)) / span if span > 0 else 1.0
            reached[vertex - 1] = len(waypoints) + min(count, max(1, int(np.ceil(along * count - 1e-9))))
        waypoints += [a + (b - a) * (k / count) for k in range(1, count + 1)]
    return waypoints, reached
