"""The world of the grasp, reach and blame tests: a fixed Panda on its post at the origin
facing +x, one work bench in front of it (its front, local +x, toward the robot), items
placed on it by world (x, y) and yaw. Ids mean nothing to the engine: they are not the
shipped scenes' ones."""

from __future__ import annotations

import math

from planners.actions import Action

BENCH_TOP_M = 0.72
#: the bench spans world x 0.30 .. 1.10 (its front at x 0.30), y -0.6 .. 0.6
BENCH = {"id": "bench_a", "cls": "Table", "pose": {"x": 0.70, "y": 0.0, "yaw": math.pi}, "size": [0.8, 1.2, BENCH_TOP_M],
         "levels": [BENCH_TOP_M], "board": 0.03}


def item(item_id: str, cls: str, size, x: float, y: float, *, yaw_deg: float = 0.0, shape: str = "box") -> dict:
    """An item standing on the bench at world (x, y), turned ``yaw_deg`` about z (world)."""
    return {"id": item_id, "cls": cls, "shape": shape, "size": list(size), "mass": 0.3,
            "pose": {"x": x, "y": y, "z": BENCH_TOP_M + size[2] / 2, "yaw": math.radians(yaw_deg)}}


def scene(items, name: str = "bench_test") -> dict:
    return {"name": name, "robot": {"model": "fixed_panda", "id": "robot_1", "base": {"x": 0.0, "y": 0.0, "yaw": 0.0}},
            "furniture": [dict(BENCH)], "items": items}


def pick(item_id: str) -> Action:
    return Action("PickObject", ("robot_1", item_id, BENCH["id"]))


def planners_used(outcome) -> set[str]:
    """The planners of the outcome's motion queries ("ik": a goal that failed its IK)."""
    return {m["planner"] for m in outcome.motions if m.get("planner")}
