"""Where a held item can be put: empty slots on a surface (the KB's ``empty_slot/3``) and
drop points over a basket, where the open hand fits between the neighbours first, then
reachable ones; the points of releases of the item there that failed come last; a
relocation keeps the corridor in front of the item it makes room for clear.
"""

from __future__ import annotations

import math
from typing import Callable, Iterable, Sequence

import numpy as np

from core.geometry import Pose, wrap_angle
from tmi import poses as ps
from tmi.actions.arm_room import outside_room
from tmi.hand_volume import HandShape, boxes_hit
from tmi.context import HeldState, TmiContext

#: the hand's sample points are up to 5 cm apart: neighbours grown by this catch a corner
#: that would fall between them
SAMPLE_MARGIN_M = 0.01
#: surface points closer than this in height are on the same level
LEVEL_TOL_M = 0.05

__all__ = ["release_points", "empty_slots", "drop_points", "item_goal", "hand_shape", "hand_fits", "hand_below_item",
           "tried_last"]


def release_points(ctx: TmiContext, held: HeldState, furniture: ps.Furniture, *, container: bool,
                   keep_clear: str = "", failed: Iterable = (), arm_room: Sequence = ()) -> list[np.ndarray]:
    """Surface points to let the item go at: a basket's drop points or a surface's slots;
    ``failed`` are the points of this item's failed releases here (tried last). Set aside for
    ``keep_clear``, the slots are outside the corridor in front of it and, where any is,
    outside ``arm_room`` (the links' boxes of its blocked pick: ``tmi.actions.arm_room``)."""
    fits = hand_fits(ctx, held, furniture)
    if container:  # a basket: drop it in from just above the rim
        points = drop_points(ctx, held, furniture, fits=fits)
    else:
        points = empty_slots(ctx, held, furniture, fits=fits)
        if keep_clear:
            points = _outside_corridor(ctx, held, furniture, points, keep_clear)
            points = _same_level_first(held, outside_room(points, held.size, arm_room) or points)
    return tried_last(points, failed, 0.5 * math.hypot(*held.size[:2]))


def _same_level_first(held: HeldState, points: list[np.ndarray]) -> list[np.ndarray]:
    """``points`` with those on the surface the held item was picked from first (in their
    order): a relocation sets an item aside where the robot has just looked (the KB knows
    what stands there), not on another level whose neighbours it may never have seen."""
    if held.picked_at is None:
        return points
    floor = held.picked_at.position[2] - 0.5 * held.size[2]
    return sorted(points, key=lambda p: abs(float(p[2]) - floor) > LEVEL_TOL_M)


def tried_last(points: list[np.ndarray], failed: Iterable, radius: float) -> list[np.ndarray]:
    """``points`` with those within ``radius`` (horizontally) of a ``failed`` one moved to
    the end, in their order: the next try after a failed release takes another slot."""
    failed = [np.asarray(f, float)[:2] for f in failed]
    if not failed:
        return list(points)

    def tried(point) -> bool:
        return any(float(np.linalg.norm(np.asarray(point)[:2] - f)) < radius for f in failed)

    return [p for p in points if not tried(p)] + [p for p in points if tried(p)]


def empty_slots(ctx: TmiContext, held: HeldState, furniture: ps.Furniture,
                fits: Callable[[np.ndarray], bool] | None = None) -> list[np.ndarray]:
    """Empty slots for the held item on ``furniture``: where the hand fits, reachable ones first."""
    # the slot must take the item at any approach yaw: ask for its footprint's diagonal square
    sx, sy, sz = held.size
    diagonal = math.hypot(sx, sy) if held.shape == "box" else max(sx, sy)
    answers = ctx.kb.ask("empty_slot", furniture.id, [diagonal, diagonal, sz], "P")
    points = [np.asarray(a["P"], float) for a in answers if "P" in a]
    reach = ctx.max_reach - ctx.params.release_reach_margin_m
    reachable = [p for p in points if ctx.motion.reach_to(p) <= reach]
    return ps.choose_slot(furniture, reachable or points, prefer_xy=ctx.motion.shoulder(), fits=fits)


def _outside_corridor(ctx: TmiContext, held: HeldState, furniture: ps.Furniture, slots, keep_clear: str):
    """The slots not in the corridor in front of ``keep_clear`` (the item a relocation
    makes room for: putting the occluder there would block it again). Not seen yet (the held
    item was moved because it may hide it), it may stand anywhere behind where the held
    item stood: the whole line of sight through that spot, front and back, is kept clear.
    On the levels above it the column in front of it is kept clear too (the arm's links)."""
    beneficiary = ctx.kb.pose(keep_clear)
    unseen = beneficiary is None
    if unseen:
        if held.picked_at is None:
            return slots
        anchor, b_size = held.picked_at, held.size
    else:
        anchor, b_size = beneficiary, ctx.kb.size(keep_clear) or (0.08, 0.08, 0.1)
    b = ps.local_xy(furniture, anchor.position)
    b_floor = anchor.position[2] - 0.5 * b_size[2]
    half = 0.5 * max(b_size[:2]) + 0.5 * math.hypot(*held.size[:2]) + 0.04
    side = half if unseen else max(half, _blocked_from(ctx, held, furniture, keep_clear, b, b_floor))

    def in_corridor(point) -> bool:
        local = ps.local_xy(furniture, point)
        if abs(point[2] - b_floor) < LEVEL_TOL_M:
            return abs(local[1] - b[1]) < side and (unseen or local[0] > b[0] - half)
        if abs(local[1] - b[1]) >= half:
            return False
        # a level above: the arm reaching in under it passes below its front (its forearm
        # and elbow ride higher than the hand), so an item set there blocks the approach
        return point[2] > b_floor and local[0] > b[0] - half

    return [p for p in slots if not in_corridor(p)]


def _blocked_from(ctx: TmiContext, held: HeldState, furniture: ps.Furniture, beneficiary: str, b, b_floor) -> float:
    """How far to the side of ``beneficiary`` (its footprint frame) the held item must stand
    again on the beneficiary's level, when it was picked there while the KB held it in the
    way (``occludes``: a blocked approach blamed it, or it stands in the line of sight): beyond
    the spot it was picked from by its whole footprint. Where it stood, the approach (any of
    its yaws, the arm's links) met it; a slot only a few centimetres off that spot is met
    again, and the relocation would repeat until the replan limit. 0 when that does not apply."""
    picked = held.picked_at
    if picked is None or abs(picked.position[2] - 0.5 * held.size[2] - b_floor) >= LEVEL_TOL_M:
        return 0.0
    if not ctx.kb.ask("occludes", held.item, beneficiary):
        return 0.0
    was = abs(float(ps.local_xy(furniture, picked.position)[1] - b[1]))
    return was + math.hypot(*held.size[:2])


def drop_points(ctx: TmiContext, held: HeldState, furniture: ps.Furniture,
                fits: Callable[[np.ndarray], bool] | None = None) -> list[np.ndarray]:
    """Points over the basket's inside, just above its rim (and above what lies in it),
    away from the items believed in it or heaped over its rim, where the hand fits; each is
    taken as the point where the item's bottom is let go (as a slot's surface point)."""
    occupied = []
    # what rests on the heap above the rim takes room too (a drop over it lands on it)
    names = {a.get("A") for predicate in ("inside", "heaped_over") for a in ctx.kb.ask(predicate, "A", furniture.id)}
    for other in sorted(names - {None, held.item}):
        pose, size = ctx.kb.pose(other), ctx.kb.size(other)
        if pose is not None and size is not None:
            occupied.append((pose.position[0], pose.position[1], pose.position[2] + 0.5 * size[2],
                             0.5 * math.hypot(size[0], size[1])))
    return ps.drop_points(furniture, held.size, occupied=occupied, prefer_xy=ctx.motion.shoulder(), fits=fits,
                          hand_below=hand_below_item(ctx, held))


def hand_below_item(ctx: TmiContext, held: HeldState) -> float:
    """How far the open hand's lowest point (fingers, hand body: ``hand_shape``) reaches below
    the bottom of the item it lets go, from the grasp (negative: it stays above it); the same
    at every point and yaw, the item set down upright as it stood."""
    goal = item_goal(ctx, held, (0.0, 0.0, 0.0), 0.0, ctx.robot.ee_pose())
    release = goal.compose(held.ee_from_item.inverse())
    lowest = float(hand_shape(ctx).points(release)[:, 2].min())
    return float(goal.position[2]) - 0.5 * held.size[2] - lowest


def item_goal(ctx: TmiContext, held: HeldState, slot, yaw: float, world_from_ee: Pose) -> Pose:
    """The item's pose at the slot: upright as it stood when picked, turned about the
    vertical so that the hand approaches along ``yaw``; the hand-item relation stays the
    grasp's. ``empty_slot/3`` answers the surface point: the centre is half its height up."""
    item_at_pick = held.picked_at or world_from_ee.compose(held.ee_from_item)
    ee_at_pick = item_at_pick.compose(held.ee_from_item.inverse())
    heading = hand_heading(ee_at_pick)
    turn = Pose.from_xyz_yaw(0.0, 0.0, 0.0, wrap_angle(yaw - heading))
    rotated = turn.compose(Pose((0, 0, 0), item_at_pick.orientation))
    centre_z = float(slot[2]) + 0.5 * held.size[2] + ctx.params.release_drop_m
    return Pose((float(slot[0]), float(slot[1]), centre_z), rotated.orientation)


def hand_heading(world_from_ee: Pose) -> float:
    """The world yaw of the hand's level nominal direction: its approach axis (z) for a
    level or tilted hand; for a hand pointing (nearly) straight down, whose z has no
    heading, the direction its x axis points against (``grasps.hand_axes``: x = -GAD level
    when the approach is turned straight down; the other way for the flipped hand, which
    is the same grasp across the diameter)."""
    matrix = world_from_ee.matrix()
    z_axis, x_axis = matrix[:3, 2], matrix[:3, 0]
    if math.hypot(z_axis[0], z_axis[1]) >= 0.5:
        return math.atan2(float(z_axis[1]), float(z_axis[0]))
    return math.atan2(float(-x_axis[1]), float(-x_axis[0]))


def hand_shape(ctx: TmiContext) -> HandShape:
    """The open hand of this robot: the gripper's opening and fingers, the params' hand body."""
    params = ctx.params
    return HandShape(opening=float(ctx.robot.max_opening), finger_depth=ctx.gripper.finger_depth,
                        finger_half_width=params.finger_half_width_m, half_width=params.hand_half_width_m,
                        length=params.hand_length_m, half_thickness=params.hand_half_thickness_m)


def hand_fits(ctx: TmiContext, held: HeldState, furniture: ps.Furniture) -> Callable[[np.ndarray], bool]:
    """Whether the open hand, releasing the item at a point with the approach straight from
    the shoulder (the first yaw a release tries), clears the items the KB believes on or in
    ``furniture``: the footprint check of ``empty_slot/3`` does not see the palm and the
    fingers around the item, which a tall neighbour beside the slot stands in."""
    names = sorted({a.get("A") for predicate in ("on_physical", "inside")
                    for a in ctx.kb.ask(predicate, "A", furniture.id)} - {None, held.item})
    boxes = [(ctx.kb.pose(n), ctx.kb.size(n)) for n in names]
    boxes = [(pose, size) for pose, size in boxes if pose is not None and size is not None]
    if not boxes:
        return lambda point: True
    shape, shoulder, world_from_ee = hand_shape(ctx), ctx.motion.shoulder(), ctx.robot.ee_pose()
    to_ee = held.ee_from_item.inverse()

    def fits(point) -> bool:
        yaw = math.atan2(point[1] - shoulder[1], point[0] - shoulder[0])
        release = item_goal(ctx, held, point, yaw, world_from_ee).compose(to_ee)
        return not boxes_hit(shape.points(release), boxes, margin=SAMPLE_MARGIN_M)

    return fits
