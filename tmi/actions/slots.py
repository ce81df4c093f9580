"""Where a held item can be put: empty slots on a surface (the KB's ``empty_slot/3``) and
drop points over a basket, reachable ones first; a relocation keeps the corridor in front
of the item it makes room for clear.
"""

from __future__ import annotations

import math

import numpy as np

from tmi import poses as ps
from tmi.context import HeldState, TmiContext

__all__ = ["release_points", "empty_slots", "drop_points"]


def release_points(ctx: TmiContext, held: HeldState, furniture: ps.Furniture, *, container: bool,
                   keep_clear: str = "") -> list[np.ndarray]:
    """Surface points to let the item go at: a basket's drop points or a surface's slots."""
    if container:  # a basket: drop it in from just above the rim
        return drop_points(ctx, held, furniture)
    slots = empty_slots(ctx, held, furniture)
    return _outside_corridor(ctx, held, furniture, slots, keep_clear) if keep_clear else slots


def empty_slots(ctx: TmiContext, held: HeldState, furniture: ps.Furniture) -> list[np.ndarray]:
    """Empty slots for the held item on ``furniture``, reachable ones first."""
    # the slot must take the item at any approach yaw: ask for its footprint's diagonal square
    sx, sy, sz = held.size
    diagonal = math.hypot(sx, sy) if held.shape == "box" else max(sx, sy)
    answers = ctx.kb.ask("empty_slot", furniture.id, [diagonal, diagonal, sz], "P")
    points = [np.asarray(a["P"], float) for a in answers if "P" in a]
    reach = ctx.max_reach - ctx.params.release_reach_margin_m
    reachable = [p for p in points if ctx.motion.reach_to(p) <= reach]
    return ps.choose_slot(furniture, reachable or points, prefer_xy=ctx.motion.shoulder())


def _outside_corridor(ctx: TmiContext, held: HeldState, furniture: ps.Furniture, slots, keep_clear: str):
    """The slots not in the corridor in front of ``keep_clear`` (the item a relocation
    makes room for: putting the occluder there would block it again)."""
    beneficiary = ctx.kb.pose(keep_clear)
    if beneficiary is None:
        return slots
    b = ps.local_xy(furniture, beneficiary.position)
    b_size = ctx.kb.size(keep_clear) or (0.08, 0.08, 0.1)
    b_floor = beneficiary.position[2] - 0.5 * b_size[2]
    half = 0.5 * max(b_size[:2]) + 0.5 * math.hypot(*held.size[:2]) + 0.04

    def in_corridor(point) -> bool:
        local = ps.local_xy(furniture, point)
        return abs(point[2] - b_floor) < 0.05 and abs(local[1] - b[1]) < half and local[0] > b[0] - half

    return [p for p in slots if not in_corridor(p)]


def drop_points(ctx: TmiContext, held: HeldState, furniture: ps.Furniture) -> list[np.ndarray]:
    """Points over the basket's inside, just above its rim (and above what lies in it),
    away from the items believed in it; each is taken as the point where the item's
    bottom is let go (as a slot's surface point)."""
    occupied = []
    for answer in ctx.kb.ask("inside", "A", furniture.id):
        other = answer.get("A")
        pose, size = ctx.kb.pose(other), ctx.kb.size(other)
        if pose is not None and size is not None:
            occupied.append((pose.position[0], pose.position[1], pose.position[2] + 0.5 * size[2],
                             0.5 * math.hypot(size[0], size[1])))
    return ps.drop_points(furniture, held.size, occupied=occupied, prefer_xy=ctx.motion.shoulder())
