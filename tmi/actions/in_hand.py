"""Where the item sits in the hand after the fingers closed (issue 25: releases that end where
they should). The relation planned for the grasp (the planned hand pose and the perceived
item) is not where the item ends: the hand's way in pushes it ahead when the grasp put its
near side deeper than the palm really is (seen on generated stores: 11-15 mm along the
approach for a box and an apple, the planned hand pose reached within 0.5 mm), and the
closing fingers shift it across. Released from the planned relation, the item then stands
that far from its slot. The hand's contact sensing says where it really is: each contact
lies on the item's surface where the item's outward normal is the contact's normal (from
the item toward the robot), so the item's centre lies the item's half extent along that
normal (its support function, from the believed orientation) behind the contact's tangent
plane. The palm's and the pads' contacts fix the centre along their normals (least squares
over all of them); along what no contact constrains the planned relation stands, and with
no contact (or none with a point) nothing changes.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from core.geometry import Pose
from tmi.actions.let_go import touching
from tmi.context import HeldState, TmiContext

__all__ = ["half_extent_along", "settled_in_hand", "touch_points"]

#: how much the planned centre counts against one contact's plane (small: a contact is a
#: measurement, the plan a guess; it only decides the directions no contact constrains)
PRIOR_WEIGHT = 1.0e-3
#: a contact normal within this angle of a face's normal is on that face
FACE_DEG = 25.0


def touch_points(ctx: TmiContext, item: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """The hand's contacts with ``item`` that carry a position: (normal, point), world frame."""
    return [(np.asarray(c[1], float), np.asarray(c[3], float)) for c in touching(ctx, item) if len(c) > 3]


def half_extent_along(size, shape: str, normal_in_item) -> float:
    """How far the item's surface point whose outward normal is the unit ``normal_in_item``
    (item frame) lies from its centre along it. A normal within ``FACE_DEG`` of a face's (a
    box's side, a cylinder's mantle or end) is that face's: half the size across it (the
    contact is on the face; a few degrees of tilt would otherwise count a tall box's corner,
    1 cm too far). Between faces (an edge or a corner touched), the support function."""
    a = np.abs(np.asarray(normal_in_item, float))
    s = np.asarray(size, float)
    near = math.cos(math.radians(FACE_DEG))
    if shape != "cylinder":
        k = int(np.argmax(a))
        return 0.5 * float(s[k]) if a[k] >= near else 0.5 * float(a @ s)
    # the cylinder's axis: the one of the three sizes that is not the diameter (z when alike)
    alike = [abs(s[1] - s[2]) < 1e-3, abs(s[0] - s[2]) < 1e-3, abs(s[0] - s[1]) < 1e-3]
    k = next((i for i in (2, 0, 1) if alike[i]), 2)
    radius, half_length = 0.25 * float(np.delete(s, k).sum()), 0.5 * float(s[k])
    across = math.sqrt(max(0.0, 1.0 - a[k] ** 2))
    if across >= near:
        return radius
    if a[k] >= near:
        return half_length
    return radius * across + half_length * a[k]


def settled_in_hand(ctx: TmiContext, held: HeldState, world_from_ee: Pose) -> HeldState:
    """``held`` with ``ee_from_item`` corrected from the hand's contacts (module docstring)."""
    touches = touch_points(ctx, held.item)
    if not touches:
        return held
    ee_from_world = world_from_ee.inverse().matrix()
    rot, shift = ee_from_world[:3, :3], ee_from_world[:3, 3]
    believed = np.asarray(held.ee_from_item.position, float)
    item_rot = held.ee_from_item.matrix()[:3, :3]
    rows, values = [], []
    for normal, point in touches:
        n = rot @ normal
        length = float(np.linalg.norm(n))
        if length < 1e-6:
            continue
        n = n / length
        rows.append(n)     # centre . n = point . n - h(n)
        values.append(float(n @ (rot @ point + shift)) - half_extent_along(held.size, held.shape, item_rot.T @ n))
    if not rows:
        return held
    a, b = np.asarray(rows), np.asarray(values)
    # least squares of the contacts' planes, the planned centre where they leave it free
    weight = PRIOR_WEIGHT
    lhs = a.T @ a + weight * np.eye(3)
    rhs = a.T @ b + weight * believed
    centre = np.linalg.solve(lhs, rhs)
    return replace(held, ee_from_item=Pose(tuple(float(v) for v in centre), held.ee_from_item.orientation))
