"""Checks of a scene as a whole, beyond its fields: ids, placements, overlaps.

``semantic_problems`` lists everything wrong (empty: fine); ``sim.scene`` turns the
list into one ``SceneError`` naming the file. Class and role checks against the
ontology are in ``sim.scene_classes``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from sim.scene import Furniture, Item, Scene

#: Tolerance of the overlap and containment checks (metres).
TOLERANCE = 1e-3


def semantic_problems(scene: "Scene") -> list[str]:
    """Everything wrong with the scene as a whole (empty list: fine)."""
    problems = _duplicate_ids(scene) + _declared_role_problems(scene)
    furniture = {f.id: f for f in scene.furniture}
    for index, item in enumerate(scene.items):
        problems += _placement_problems(item, index, furniture)
        if item.believed_at is not None and item.believed_at not in furniture:
            problems.append(f"items[{index}].believed_at: expected a furniture id ({', '.join(furniture)}), "
                            f"got {item.believed_at!r}")
    if not problems:
        problems += _overlaps(scene)
    return problems


def _declared_role_problems(scene: "Scene") -> list[str]:
    """Only one furniture may be declared the home (where orders go, the robot returns)."""
    homes = [f.id for f in scene.furniture if "home" in f.roles]
    if len(homes) > 1:
        return [f"furniture: roles: {', '.join(homes)} are all declared 'home'; expected one home"]
    return []


def _duplicate_ids(scene: "Scene") -> list[str]:
    seen: dict[str, str] = {scene.robot.id: "robot.id"}
    problems = []
    entries = [(f"furniture[{i}].id", f.id) for i, f in enumerate(scene.furniture)]
    entries += [(f"items[{i}].id", item.id) for i, item in enumerate(scene.items)]
    for path, identifier in entries:
        if identifier in seen:
            problems.append(f"{path}: duplicate id {identifier!r} (already used by {seen[identifier]})")
        else:
            seen[identifier] = path
    return problems


def _placement_problems(item: "Item", index: int, furniture: dict[str, "Furniture"]) -> list[str]:
    if item.placement is None:
        return []
    place = item.placement
    path = f"items[{index}].placement"
    if place.on not in furniture:
        return [f"{path}.on: expected a furniture id ({', '.join(furniture)}), got {place.on!r}"]
    host = furniture[place.on]
    if place.level >= len(host.levels):
        return [f"{path}.level: expected 0..{len(host.levels) - 1} ({host.id} has {len(host.levels)} levels), "
                f"got {place.level}"]
    x_min, x_max, y_min, y_max = host.inner_extent()
    corners = footprint(place.offset[0], place.offset[1], place.yaw, item)
    problems = []
    if (corners[:, 0].min() < x_min - TOLERANCE or corners[:, 0].max() > x_max + TOLERANCE
            or corners[:, 1].min() < y_min - TOLERANCE or corners[:, 1].max() > y_max + TOLERANCE):
        problems.append(f"{path}: {item.id} sticks out of {host.id} level {place.level} (usable x "
                        f"{x_min:.3f}..{x_max:.3f}, y {y_min:.3f}..{y_max:.3f} in the furniture frame)")
    if item.size[2] > host.clearance_above(place.level) + TOLERANCE:
        problems.append(f"{path}: {item.id} ({item.size[2]} m tall) does not fit under the board above "
                        f"level {place.level} of {host.id} ({host.clearance_above(place.level):.3f} m free)")
    return problems


def footprint(x: float, y: float, yaw: float, item: "Item") -> np.ndarray:
    """Corners (4x2) of the item's rectangle on the floor plane."""
    hx, hy = item.size[0] / 2, item.size[1] / 2
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    return local @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def _overlaps(scene: "Scene") -> list[str]:
    """Pairs of items whose cuboids intersect (separating-axis test, cylinders as boxes)."""
    boxes = []
    for index, item in enumerate(scene.items):
        pose = scene.item_world_pose(item)
        z = pose.position[2]
        corners = footprint(pose.position[0], pose.position[1], pose.yaw, item)
        boxes.append((index, item, corners, z - item.size[2] / 2, z + item.size[2] / 2))
    problems = []
    for a in range(len(boxes)):
        for b in range(a + 1, len(boxes)):
            ia, item_a, ca, lo_a, hi_a = boxes[a]
            ib, item_b, cb, lo_b, hi_b = boxes[b]
            if hi_a <= lo_b + TOLERANCE or hi_b <= lo_a + TOLERANCE:
                continue
            if rectangles_overlap(ca, cb):
                problems.append(f"items[{ib}]: {item_b.id} overlaps {item_a.id} (items[{ia}])")
    return problems


def rectangles_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    for corners in (a, b):
        for k in range(2):
            edge = corners[k + 1] - corners[k]
            axis = np.array([-edge[1], edge[0]])
            axis /= np.linalg.norm(axis)
            pa, pb = a @ axis, b @ axis
            if pa.max() <= pb.min() + TOLERANCE or pb.max() <= pa.min() + TOLERANCE:
                return False
    return True
