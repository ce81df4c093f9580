"""How far an order moved what it should not have: every item but the goal item, measured in
the simulator before and after the order (``others``), of them the items the robot never
picked (``collateral``: a neighbour pushed or dragged, not one set aside on purpose), and how
far the goal item ended from the slot the robot meant to set it down on (the pose the KB was
told at its last release).

Benchmarks and tests only: it reads the simulator's ground truth, which the engine never sees.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def item_positions(world) -> dict[str, np.ndarray]:
    """The true position of every movable object of a ``SimWorld``."""
    return {name: np.asarray(world.ground_truth_pose(name).position) for name in world.item_ids()}


def displaced_mm(before: dict[str, np.ndarray], after: dict[str, np.ndarray], goal_item: str) -> list[float]:
    """How far (mm) each item other than ``goal_item`` moved between two ``item_positions``;
    an item that left the world (handed over) is not counted."""
    return [float(np.linalg.norm(after[name] - start)) * 1000.0
            for name, start in before.items() if name != goal_item and name in after]


def picked_items(kb, items) -> set[str]:
    """The ``items`` the robot picked up (a Grasping event in the KB: the hand held it, whether
    to deliver it or to set it aside); an item only pushed, knocked or slipped is not one."""
    picked = set()
    for name in items:
        try:
            events = kb.events(name)
        except Exception:  # noqa: BLE001 - an id the KB never heard of was never picked
            continue
        if any(e["type"] == "Grasping" for e in events):
            picked.add(name)
    return picked


def collateral_mm(before: dict[str, np.ndarray], after: dict[str, np.ndarray], goal_item: str,
                  picked: set[str]) -> list[float]:
    """How far (mm) each item moved that was neither the goal item nor ``picked`` (collateral)."""
    return displaced_mm({n: p for n, p in before.items() if n not in picked}, after, goal_item)


def release_slot(kb, item: str) -> tuple[float, float, float] | None:
    """Where the robot last meant to set ``item`` down: the pose of its last Releasing event
    that carried one (a release into a container tells none)."""
    releases = [e for e in kb.events(item) if e["type"] == "Releasing" and "pose" in e]
    return tuple(releases[-1]["pose"]["position"]) if releases else None


def goal_offset_mm(world, kb, item: str) -> float | None:
    """How far (mm, horizontally) ``item`` ended from its release slot; None when it was never
    set down on one. Horizontally: the hand lets go a little above the surface on purpose."""
    slot = release_slot(kb, item)
    if slot is None or item not in world.item_ids():
        return None
    ended = np.asarray(world.ground_truth_pose(item).position)
    return float(np.linalg.norm(ended[:2] - np.asarray(slot[:2]))) * 1000.0


def p95_max(values: list[float]) -> dict[str, Any]:
    """``{"p95": ..., "max": ...}`` of a list of millimetres (None for an empty list)."""
    if not values:
        return {"p95": None, "max": None}
    return {"p95": round(float(np.percentile(values, 95)), 1), "max": round(max(values), 1)}


def summary(others: list[float], goals: list[float | None], collateral: list[float] | None = None) -> dict[str, Any]:
    """The benchmark's ``displaced_mm``: others' p95 and max over every order, goal items' too,
    and (``collateral`` given) those of the items the robot never picked."""
    kept = [g for g in goals if g is not None and math.isfinite(g)]
    other, goal = p95_max(others), p95_max(kept)
    figures = {"others_p95": other["p95"], "others_max": other["max"], "goal_p95": goal["p95"], "goal_max": goal["max"]}
    if collateral is not None:
        side = p95_max(collateral)
        figures.update(collateral_p95=side["p95"], collateral_max=side["max"])
    return figures
