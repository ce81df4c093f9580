"""Table 3 of the paper (section IV.C.4): TMI + AM generating grasp poses and motions in clutter.

Set 1: eight objects that can be grasped from any direction (cylinders) are placed
uniformly at random in a confined shelf space; the robot plans a grasp of each of the
four front objects (Locations 1-4, left to right as the robot sees them).
Set 2: a box that can only be grasped across its narrow side (limited reachable
directions) stands at the centre, rotated -40, 0 or 40 degrees (Orientations 1-3),
among randomly placed neighbours.

350 seeded instances in all (Set 1: 50 arrangements x 4 locations; Set 2: 50 x 3).
Per row: the success rate of finding grasp poses and collision-free motions within
the TMI's 11 yaw tries, the mean number of tries, and the mean motion planning time
until success (successful instances).

The robot stands at one base pose in front of the shelf (computed by the TMI for the
middle of the front row) and believes the object poses it would have perceived (the
benchmark tells the KB the poses, as perception would, so the figures measure the TMI
and the motion planner, not perception).

Usage::

    python benchmarks/tmi_table3.py [--instances N] [--json] [--plot FILE] [--seed S]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

SHELF = {"id": "shelf_1", "cls": "Shelf", "pose": {"x": 0.0, "y": 0.0, "yaw": 0.0}, "size": [0.4, 0.8, 1.25],
         "levels": [0.3, 0.8], "board": 0.02, "colour": [0.8, 0.75, 0.65]}
CYLINDER = {"shape": "cylinder", "size": [0.066, 0.066, 0.12], "cls": "SodaCan", "mass": 0.3}
TARGET_BOX = {"shape": "box", "size": [0.12, 0.055, 0.16], "cls": "CookieBox", "mass": 0.2}
LEVEL = 1
FRONT_X = (0.07, 0.13)  # furniture-frame x range of the front row (front face at 0.2)
BACK_X = (-0.12, -0.02)
LANES = (-0.24, -0.08, 0.08, 0.24)  # y centres of the four front locations (world -y = robot's left)
LANE_JITTER = 0.025
ORIENTATIONS_DEG = (-40.0, 0.0, 40.0)


def _free(points, xy, min_gap) -> bool:
    return all(math.hypot(xy[0] - q[0], xy[1] - q[1]) >= min_gap for q in points)


def _sample(rng, region, taken, min_gap, tries=500):
    for _ in range(tries):
        xy = (rng.uniform(*region[0]), rng.uniform(*region[1]))
        if _free(taken, xy, min_gap):
            return xy
    raise RuntimeError(f"could not place an object in {region} with gap {min_gap}")


def set1_arrangement(rng) -> list[dict]:
    """Four front objects (one per location, jittered) and four anywhere behind them."""
    items, taken = [], []
    gap = CYLINDER["size"][0] + 0.012
    for k, lane in enumerate(LANES):
        xy = _sample(rng, (FRONT_X, (lane - LANE_JITTER, lane + LANE_JITTER)), taken, gap)
        taken.append(xy)
        items.append(_item(f"soda_can_{k + 1}", CYLINDER, xy, 0.0))
    for k in range(4):
        xy = _sample(rng, (BACK_X, (-0.34, 0.34)), taken, gap)
        taken.append(xy)
        items.append(_item(f"soda_can_{k + 5}", CYLINDER, xy, 0.0))
    return items


def set2_arrangement(rng, orientation_deg: float) -> list[dict]:
    """The target box at the centre of the front row, rotated; neighbours at random,
    kept out of the corridor in front of the target (that corridor is how it is reached)."""
    target_xy = (0.09, 0.0)
    items = [_item("cookie_box_1", TARGET_BOX, target_xy, math.radians(orientation_deg))]
    taken = [target_xy]
    gap = CYLINDER["size"][0] + 0.012
    target_gap = 0.5 * math.hypot(*TARGET_BOX["size"][:2]) + 0.5 * CYLINDER["size"][0] + 0.03
    count = 0
    while count < 6:
        xy = _sample(rng, ((-0.12, 0.13), (-0.34, 0.34)), taken, gap)
        if math.hypot(xy[0] - target_xy[0], xy[1] - target_xy[1]) < target_gap:
            continue
        if xy[0] > 0.0 and abs(xy[1]) < 0.12:  # in front of the target: its approach corridor
            continue
        taken.append(xy)
        items.append(_item(f"soda_can_{count + 1}", CYLINDER, xy, 0.0))
        count += 1
    return items


def _item(item_id: str, spec: dict, xy, yaw: float) -> dict:
    return {"id": item_id, "cls": spec["cls"], "shape": spec["shape"], "size": list(spec["size"]), "mass": spec["mass"],
            "placement": {"on": SHELF["id"], "level": LEVEL, "offset": [float(xy[0]), float(xy[1])], "yaw": float(yaw)}}


def scene_dict(items: list[dict], robot_base) -> dict:
    return {"name": "table3", "robot": {"model": "mobile_panda", "id": "robot_1",
                                        "base": {"x": robot_base[0], "y": robot_base[1], "yaw": robot_base[2]}},
            "furniture": [SHELF], "items": items}
