"""Checks of a scene as a whole, beyond its fields: ids, placements, overlaps.

``semantic_problems`` lists everything wrong (empty: fine); ``sim.scene`` turns the
list into one ``SceneError`` naming the file. Class and role checks against the
ontology are in ``sim.scene.classes``.
"""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING

import numpy as np

from core.errors import shown

if TYPE_CHECKING:
    from sim.scene import Furniture, Item, Scene

#: Tolerance of the overlap and containment checks (metres).
TOLERANCE = 1e-3


#: an item whose bounding box spans more grid cells than this is checked against every item
MAX_CELLS_PER_ITEM = 64
#: the overlap check stops after this many overlapping pairs (a message lists at most 20 problems)
MAX_OVERLAPS = 20


def semantic_problems(scene: "Scene") -> list[str]:
    """Everything wrong with the scene as a whole (empty list: fine). Linear in the number of
    items, except the overlap check, which only compares items sharing a grid cell."""
    problems = _duplicate_ids(scene) + _declared_role_problems(scene)
    furniture = {f.id: f for f in scene.furniture}
    for index, item in enumerate(scene.items):
        problems += _placement_problems(item, index, furniture)
        if item.believed_at is not None and item.believed_at not in furniture:
            problems.append(f"items[{index}].believed_at: expected a furniture id ({_ids(furniture)}), "
                            f"got {shown(item.believed_at)}")
    if not problems:
        problems += _overlaps(scene, furniture)
    return problems


def _ids(furniture: dict[str, "Furniture"], limit: int = 20) -> str:
    ids = ", ".join(list(furniture)[:limit])
    return ids + (f", ... ({len(furniture)} in all)" if len(furniture) > limit else "")


def _declared_role_problems(scene: "Scene") -> list[str]:
    """Only one furniture may be declared the home (where orders go, the robot returns)."""
    homes = [f.id for f in scene.furniture if "home" in f.roles]
    if len(homes) > 1:
        return [f"furniture: roles: {', '.join(homes)} are all declared 'home'; expected one home"]
    return []


#: the id the simulated world gives its ground plane
FLOOR_ID = "floor"
#: ids the simulated world gives bodies of its own: a scene id may not take one
WORLD_IDS = {FLOOR_ID: "the world's floor"}


def _duplicate_ids(scene: "Scene") -> list[str]:
    """Every id in one namespace: the robot, its hand, the world's own bodies, furniture, items."""
    seen: dict[str, str] = dict(WORLD_IDS)
    problems = []
    for path, identifier in (("robot.id", scene.robot.id), ("robot.hand", scene.robot.hand)):
        if identifier in seen:
            problems.append(f"{path}: duplicate id {shown(identifier)} (already used by {seen[identifier]})")
        seen.setdefault(identifier, path)
    entries = [(f"furniture[{i}].id", f.id) for i, f in enumerate(scene.furniture)]
    entries += [(f"items[{i}].id", item.id) for i, item in enumerate(scene.items)]
    for path, identifier in entries:
        if identifier in seen:
            problems.append(f"{path}: duplicate id {shown(identifier)} (already used by {seen[identifier]})")
        else:
            seen[identifier] = path
    return problems


def _placement_problems(item: "Item", index: int, furniture: dict[str, "Furniture"]) -> list[str]:
    if item.placement is None:
        return []
    place = item.placement
    path = f"items[{index}].placement"
    if place.on not in furniture:
        return [f"{path}.on: expected a furniture id ({_ids(furniture)}), got {shown(place.on)}"]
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


def _overlaps(scene: "Scene", furniture: dict[str, "Furniture"]) -> list[str]:
    """Pairs of items whose cuboids intersect (separating-axis test, cylinders as boxes).

    Items go into a 3-D grid of cells about twice the typical item's size; only items
    sharing a cell are compared, so a scene of n items costs about n, not n^2, tests.
    """
    boxes = []
    for index, item in enumerate(scene.items):
        host = None if item.placement is None else furniture[item.placement.on]
        pose = item.world_pose(host)
        z = pose.position[2]
        corners = footprint(pose.position[0], pose.position[1], pose.yaw, item)
        low = (*corners.min(axis=0), z - item.size[2] / 2)
        high = (*corners.max(axis=0), z + item.size[2] / 2)
        boxes.append((index, item, corners, low, high))
    if not boxes:
        return []
    found: dict[tuple[int, int], str] = {}
    checked: set[tuple[int, int]] = set()
    everything = list(range(len(boxes)))
    large = _grid_pairs(boxes, everything, everything, found, checked)
    if large and len(found) < MAX_OVERLAPS:  # items much bigger than the typical one: a coarser grid
        still = _grid_pairs(boxes, everything, large, found, checked)
        for a in still:  # bigger still (rare): compared with every item
            for b in everything:
                if len(found) < MAX_OVERLAPS:
                    _check_pair(boxes, a, b, found, checked)
    problems = [found[p] for p in sorted(found)]
    return problems + (["... more overlaps not listed"] if len(found) >= MAX_OVERLAPS else [])


def _grid_pairs(boxes: list, members: list[int], scale_of: list[int], found: dict, checked: set) -> list[int]:
    """Check the pairs of ``members`` sharing a cell of a grid sized by ``scale_of`` (cells twice
    their median extent); pairs where neither is in ``scale_of`` are skipped unless it is all.
    Returns the items spanning more than ``MAX_CELLS_PER_ITEM`` cells (not checked here)."""
    extents = sorted(max(h - lo for lo, h in zip(boxes[k][3], boxes[k][4])) for k in scale_of)
    cell = max(2 * extents[len(extents) // 2], 0.01)
    subset = None if len(scale_of) == len(boxes) else set(scale_of)
    grid: dict[tuple[int, ...], list[int]] = {}
    too_big = []
    for k in members:
        first = [math.floor(v / cell) for v in boxes[k][3]]
        last = [math.floor(v / cell) for v in boxes[k][4]]
        if math.prod(b - a + 1 for a, b in zip(first, last)) > MAX_CELLS_PER_ITEM:
            too_big.append(k)
            continue
        for key in itertools.product(*(range(a, b + 1) for a, b in zip(first, last))):
            grid.setdefault(key, []).append(k)
    for cell_members in grid.values():
        if subset is not None and not any(k in subset for k in cell_members):
            continue
        ordered = sorted(cell_members, key=lambda k: boxes[k][3][0])  # sort and sweep along x
        for position, a in enumerate(ordered):
            high_x = boxes[a][4][0] + TOLERANCE
            for b in ordered[position + 1:]:
                if boxes[b][3][0] >= high_x:
                    break
                if subset is None or a in subset or b in subset:
                    _check_pair(boxes, a, b, found, checked)
                if len(found) >= MAX_OVERLAPS:  # enough to report: a pile of items must not cost n^2
                    return []
    return too_big


def _check_pair(boxes: list, a: int, b: int, found: dict, checked: set) -> None:
    pair = (min(a, b), max(a, b))
    if a == b or pair in checked:
        return
    checked.add(pair)
    if _boxes_overlap(boxes[pair[0]], boxes[pair[1]]):
        (ia, item_a), (ib, item_b) = boxes[pair[0]][:2], boxes[pair[1]][:2]
        found[pair] = f"items[{ib}]: {item_b.id} overlaps {item_a.id} (items[{ia}])"


def _boxes_overlap(box_a: tuple, box_b: tuple) -> bool:
    _, _, ca, low_a, high_a = box_a
    _, _, cb, low_b, high_b = box_b
    if any(hi_a <= lo_b + TOLERANCE or hi_b <= lo_a + TOLERANCE
           for lo_a, hi_a, lo_b, hi_b in zip(low_a, high_a, low_b, high_b)):
        return False
    return rectangles_overlap(ca, cb)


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
