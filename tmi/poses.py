"""Goal and intermediate poses (paper III.B.4 (B), (C)) from the knowledge base's beliefs.

- Base pose for a target (an item, an empty slot or a piece of furniture): on the
  furniture's front (local +x) side, facing it, at a standoff from which the camera sees
  the place and the arm reaches the target with a side grasp.
- Viewpoints for FindObj: the base pose first, then others shifted sideways and back
  ("change the base pose to look again").
- Release pose: an empty slot from ``empty_slot/3`` on the destination surface, with
  clearance from its neighbours, where the open hand fits (``HandShape``, ``boxes_hit``),
  preferring the front and the robot's reach. Into a
  container (a Basket) the item is dropped instead: held just above the rim over the
  inside of the footprint (``drop_points``), so the hand never reaches down past a wall.
- Intermediate poses lie along the approach direction (see ``tmi.grasps``) so the long
  motion ends in free space and only the short approach is near clutter.

Everything here is arithmetic on poses the KB believes: never the simulator's truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Protocol

import numpy as np

from core.errors import DomainError, QueryError
from core.geometry import Pose, wrap_angle

__all__ = [
    "BasePoseModel",
    "Furniture",
    "furniture_of",
    "front_normal",
    "base_pose_for_point",
    "base_pose_for_target",
    "viewpoint",
    "choose_slot",
    "drop_points",
    "HandShape",
    "boxes_hit",
    "local_xy",
    "support_of",
    "KnowledgeBase",
]


class KnowledgeBase(Protocol):
    """The part of ``kb.KnowledgeBase`` the TMI reads and writes (its beliefs)."""

    def pose_of(self, individual: str) -> Pose | None: ...

    def size_of(self, individual: str): ...

    def class_of(self, individual: str) -> str: ...

    def furniture_info(self, individual: str) -> dict: ...

    def ask(self, predicate: str, *args) -> list[dict[str, Any]]: ...

    def events(self, individual: str) -> list[dict[str, Any]]: ...

    def individuals(self, cls: str = "SpatialThing") -> list[str]: ...


@dataclass(frozen=True)
class BasePoseModel:
    """How the robot stands at a piece of furniture.

    ``reach`` is the preferred horizontal distance from the arm's shoulder to a side-grasp
    target (comfortably inside the arm's workspace); ``arm_offset`` is where the shoulder
    sits in the base frame (x forward, y left); ``clearance`` keeps the base's footprint
    (``robot_radius``) off the furniture front.
    """

    reach: float = 0.55
    arm_offset: tuple[float, float] = (0.0, 0.0)
    robot_radius: float = 0.3
    clearance: float = 0.05
    lateral_step: float = 0.25
    back_step: float = 0.15
    #: beyond ``shallow_depth`` inside the front, the shoulder stands farther back by this
    #: fraction of the extra depth (a bent arm's elbow would rise into the board above)
    deep_stretch: float = 0.8
    shallow_depth: float = 0.10


@dataclass(frozen=True)
class Furniture:
    """A piece of furniture as the KB knows it a priori: footprint pose, size, levels."""

    id: str
    pose: Pose
    size: tuple[float, float, float]
    levels: tuple[float, ...] = ()

    @property
    def front_x(self) -> float:
        """Local x of the front face."""
        return 0.5 * self.size[0]


def furniture_of(kb: KnowledgeBase, furniture_id: str) -> Furniture:
    """Read a furniture's a-priori pose, size and levels from the KB."""
    info = kb.furniture_info(furniture_id)
    if not info:
        raise DomainError(f"unknown furniture {furniture_id!r}: the KB has no pose and size for it")
    pose = info["pose"]
    if not isinstance(pose, Pose):
        pose = Pose.from_xyz_yaw(*_xyz_yaw(pose))
    return Furniture(furniture_id, pose, tuple(float(v) for v in info["size"]), tuple(info.get("levels") or ()))


def _xyz_yaw(value) -> tuple[float, float, float, float]:
    values = list(value)
    if len(values) == 3:  # x, y, yaw
        return values[0], values[1], 0.0, values[2]
    return values[0], values[1], values[2], values[3]


def front_normal(furniture: Furniture) -> np.ndarray:
    """The world direction out of the furniture's front face (its local +x)."""
    yaw = furniture.pose.yaw
    return np.array([math.cos(yaw), math.sin(yaw)])


def local_xy(furniture: Furniture, point) -> np.ndarray:
    """A world point in the furniture's footprint frame (x toward the front, y to its left)."""
    yaw = furniture.pose.yaw
    d = np.asarray(point, float)[:2] - np.asarray(furniture.pose.position[:2])
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])


def _world_xy(furniture: Furniture, local) -> np.ndarray:
    yaw = furniture.pose.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    return np.asarray(furniture.pose.position[:2]) + np.array([c * local[0] - s * local[1], s * local[0] + c * local[1]])


def base_pose_for_point(
    furniture: Furniture,
    point,
    model: BasePoseModel = BasePoseModel(),
    *,
    lateral: float = 0.0,
    back: float = 0.0,
) -> Pose:
    """The base pose facing ``furniture`` from its front with the shoulder ``reach`` from ``point``.

    The base looks along the furniture's -x (yaw = furniture yaw + pi) and stands in line
    with the point (plus ``lateral``), never closer to the front than its radius plus the
    clearance.
    """
    local = local_xy(furniture, point)
    # in the furniture frame the base's forward axis is -x, its left axis is -y; a point
    # deep inside is reached with the arm stretched (the forearm flat under the board above)
    depth = furniture.front_x - local[0]
    shoulder_x = local[0] + model.reach + model.deep_stretch * max(0.0, depth - model.shallow_depth)
    base_x = shoulder_x + model.arm_offset[0]
    base_x = max(base_x, furniture.front_x + model.robot_radius + model.clearance) + back
    base_y = local[1] + model.arm_offset[1] + lateral
    xy = _world_xy(furniture, (base_x, base_y))
    return Pose.from_xyz_yaw(xy[0], xy[1], 0.0, wrap_angle(furniture.pose.yaw + math.pi))


def base_pose_for_target(
    kb: KnowledgeBase,
    target: str,
    model: BasePoseModel = BasePoseModel(),
    *,
    furniture_id: str | None = None,
    lateral: float = 0.0,
    back: float = 0.0,
) -> Pose:
    """Base pose for a target the KB knows: an item (its believed pose) or a furniture.

    For an item, ``furniture_id`` names the furniture it is on (looked up with
    ``on_physical`` when not given); an item with no believed pose or a furniture is
    served from the middle of the furniture's front.
    """
    furniture = None
    if furniture_id is None and _is_furniture(kb, target):
        furniture_id = target
    if furniture_id is None:
        furniture_id = support_of(kb, target)
    if furniture_id is None:
        raise DomainError(f"{target}: no furniture to stand at (the KB knows no support for it)")
    furniture = furniture_of(kb, furniture_id)
    pose = kb.pose_of(target) if target != furniture_id else None
    if pose is None:
        point = _world_xy(furniture, (0.0, 0.0))
    else:
        point = pose.position
    return base_pose_for_point(furniture, point, model, lateral=lateral, back=back)


def _is_furniture(kb: KnowledgeBase, individual: str) -> bool:
    try:
        return bool(kb.furniture_info(individual))
    except QueryError:  # an unknown id, or an item: not furniture
        return False


def support_of(kb: KnowledgeBase, item: str) -> str | None:
    """The furniture an item is believed to stand on (``on_physical``, transitively), else
    where it is believed to be (``believed_at``: last seen there, or stocked there), unless
    the item's latest pose (a perception, or where it was let go) lies off that furniture:
    then the furniture under that pose, or None (the item is not where it was believed)."""
    seen = {item}
    current = item
    for _ in range(4):
        answers = kb.ask("on_physical", current, "S")
        supports = [a["S"] for a in answers if a.get("S") not in seen]
        if not supports:
            return _believed_place(kb, item) if current == item else None
        for s in supports:
            if _is_furniture(kb, s):
                return s
        current = supports[0]
        seen.add(current)
    return None


def _believed_place(kb: KnowledgeBase, item: str) -> str | None:
    """``believed_at`` unless the item's latest pose contradicts it (see ``support_of``)."""
    believed = [a["F"] for a in kb.ask("believed_at", item, "F")]
    position = _latest_position(kb, item)
    if position is None:
        return believed[0] if believed else None
    if believed and _is_furniture(kb, believed[0]) and _over(furniture_of(kb, believed[0]), position):
        return believed[0]
    return _furniture_under(kb, position)


def _furniture_under(kb: KnowledgeBase, position) -> str | None:
    """The furniture with a level nearest below a world point over its footprint, if any."""
    best = None
    for individual in kb.individuals("Furniture"):
        furniture = furniture_of(kb, individual)
        levels = [z for z in furniture.levels or (furniture.size[2],) if z <= position[2]]
        if levels and _over(furniture, position):
            candidate = (float(position[2]) - max(levels), individual)
            best = candidate if best is None else min(best, candidate)
    return None if best is None else best[1]


def _latest_position(kb: KnowledgeBase, item: str):
    """The world position of the item's latest pose event (a perception, or a release with a
    pose), or None when it has none or was grasped since (it went where the hand took it)."""
    position = None
    # by time, ties in the order they were told (a perception may be told late)
    for event in sorted(kb.events(item), key=lambda e: float(e.get("time", 0.0))):
        if event.get("type") == "Grasping":
            position = None
        elif "pose" in event:
            position = np.asarray(event["pose"]["position"], float)
    return position


def _over(furniture: Furniture, position) -> bool:
    """Whether a world point lies over the furniture's footprint."""
    local = local_xy(furniture, position)
    return abs(local[0]) <= 0.5 * furniture.size[0] and abs(local[1]) <= 0.5 * furniture.size[1]


def viewpoint(
    furniture: Furniture, point, attempt: int = 0, model: BasePoseModel = BasePoseModel(), *,
    span: float | None = None,
) -> Pose:
    """The ``attempt``-th base pose to look at ``point`` from: straight on first, then
    shifted sideways (left, right) and backed off for a wider view.

    ``span``: the width to look over around ``point`` (a search of a whole furniture: its
    width). The k-th pair of sideways views stands ``max(k * lateral_step, span / 2 / k)``
    aside, so the first pair looks from in front of the ends: the robot's own arm, in front
    of the camera, hides a wedge of the view beside the base's heading, and a fixed small
    step left an item near a wide furniture's end in that wedge from every viewpoint."""
    if attempt <= 0:
        return base_pose_for_point(furniture, point, model)
    k = (attempt + 1) // 2
    side = 1.0 if attempt % 2 == 1 else -1.0
    aside = k * model.lateral_step
    if span is not None and span > 0:
        aside = max(aside, span / 2 / k)
    return base_pose_for_point(furniture, point, model, lateral=side * aside, back=k * model.back_step)


def choose_slot(
    furniture: Furniture,
    candidates: Iterable,
    *,
    level_z: float | None = None,
    prefer_xy=None,
    fits: Callable[[np.ndarray], bool] | None = None,
) -> list[np.ndarray]:
    """Order empty-slot centres: where the hand fits, on the wanted level, near the front,
    near ``prefer_xy``.

    The KB's ``empty_slot/3`` has already kept the slot's footprint clear of neighbours;
    the hand around the item reaches beyond it (a tall neighbour beside the slot stands
    where the palm goes): ``fits(point)`` says whether it fits, and slots where it does
    not come last (still tried when nothing else is left: the yaw variation may fit).
    """
    points = [np.asarray(c, float) for c in candidates]
    if level_z is not None:
        on_level = [p for p in points if abs(p[2] - level_z) < 0.25]
        points = on_level or points

    def cost(p):
        local = local_xy(furniture, p)
        depth = furniture.front_x - local[0]
        side = 0.0 if prefer_xy is None else float(np.linalg.norm(p[:2] - np.asarray(prefer_xy)[:2]))
        return depth + 0.5 * side

    blocked = {id(p): fits is not None and not fits(p) for p in points}
    return sorted(points, key=lambda p: (blocked[id(p)], cost(p)))


def drop_points(
    furniture: Furniture,
    item_size,
    *,
    wall: float = 0.015,
    clearance: float = 0.01,
    occupied: Iterable = (),
    prefer_xy=None,
    step: float = 0.04,
    fits: Callable[[np.ndarray], bool] | None = None,
    hand_below: float | None = None,
) -> list[np.ndarray]:
    """Where to let go of an item over a container: world points (x, y, z) in the footprint.

    x, y: a grid over the inside of the walls, inset so that the item's footprint (its
    diagonal, any yaw) stays within them; z: the rim (the furniture's height) plus
    ``clearance``; with ``hand_below`` (how far the open hand reaches below the bottom of the
    item it holds; negative: it stays above it) as low as the hand stays ``clearance`` above
    the rim, down to ``clearance`` above the floor (a tall item dropped from the rim of a
    shallow tray falls over). ``occupied`` are the items already inside as (x, y, top z, radius):
    points whose footprint overlaps one come last, raised above its top. The point is
    where the item's bottom is let go (as an ``empty_slot/3`` answer is the surface
    point). Best first: clear of the items inside and where the hand fits (``fits(point)``:
    the fingers and the palm clear of what stands up inside), then nearest ``prefer_xy``
    (the arm's shoulder: a short reach; the basket fills from its near end), then the centre.
    """
    depth, width, height = furniture.size
    sx, sy = float(item_size[0]), float(item_size[1])
    half = 0.5 * math.hypot(sx, sy) + 0.02   # a falling item must not catch on a wall
    x_max, y_max = max(0.5 * depth - wall - half, 0.0), max(0.5 * width - wall - half, 0.0)
    xs = np.arange(-x_max, x_max + 1e-9, step) if x_max > 0 else np.array([0.0])
    ys = np.arange(-y_max, y_max + 1e-9, step) if y_max > 0 else np.array([0.0])
    others = [np.asarray(o, float) for o in occupied]
    floor = float(furniture.levels[0]) if furniture.levels else 0.0
    scored = []
    for lx in xs:
        for ly in ys:
            xy = _world_xy(furniture, (lx, ly))
            under, blocked = floor, 0
            for o in others:
                if np.linalg.norm(o[:2] - xy) < half + o[3]:
                    under, blocked = max(under, float(o[2])), 1
            z = max(float(height), under) + clearance
            if hand_below is not None:  # lower, while the hand clears the rim (never higher)
                z = min(z, max(under + clearance, float(height) + clearance + hand_below))
            point = np.array([xy[0], xy[1], z])
            reach = 0.0 if prefer_xy is None else float(np.linalg.norm(xy - np.asarray(prefer_xy)[:2]))
            unfit = int(fits is not None and not fits(point))
            scored.append(((blocked, unfit, round(reach, 3), round(math.hypot(lx, ly), 3)), point))
    return [point for _, point in sorted(scored, key=lambda pair: pair[0])]
