"""The fulfillment episode of ``benchmarks/fulfillment.py`` and ``benchmarks/scale.py``:
one seeded grocery order from the display to the counter with faults on.

``fulfillment_episode`` is the episode function the runner (``knowplan.episodes``) calls,
serially or in a Ray worker: a task ``{"seed": s}`` (the target is drawn from the seed).
"""

from __future__ import annotations

import functools
import os
import time

import numpy as np

from knowplan.engine import Engine
from sim import load_scene
from tmi.grasps import GripperModel

FAULTS = {"pose_noise_m": 0.01, "grasp_slip_probability": 0.1, "base_slip_max_m": 0.05}
DISPLAY, COUNTER = "display_1", "counter_1"
SCENE = "grocery"


def too_wide(scene, gripper: GripperModel | None = None) -> list[str]:
    """Display items the gripper cannot close on from any side (an order of one ends NO_GRASP)."""
    gripper = gripper or GripperModel()
    return [item.id for item in scene.items
            if item.placement and item.placement.on == DISPLAY and not gripper.fits(min(item.size[:2]))]


def occluded_and_clear(scene) -> tuple[list[str], list[str]]:
    """Orderable display items (not too wide for the gripper) split by whether another item
    stands in front of them (scene geometry)."""
    excluded = set(too_wide(scene))
    items = [item for item in scene.items if item.placement and item.placement.on == DISPLAY]
    occluded, clear = [], []
    for item in items:
        in_front = [
            other for other in items
            if other is not item and other.placement.level == item.placement.level
            and other.placement.offset[0] > item.placement.offset[0]
            and abs(other.placement.offset[1] - item.placement.offset[1]) < (other.size[1] + item.size[1]) / 2
        ]
        if item.id not in excluded:
            (occluded if in_front else clear).append(item.id)
    return occluded, clear


def choose_target(rng: np.random.Generator, occluded: list[str], clear: list[str]) -> str:
    pool = occluded if occluded and rng.random() < 1.0 / 3.0 else clear
    return str(rng.choice(sorted(pool)))


@functools.lru_cache(maxsize=1)
def _pools() -> tuple[list[str], list[str]]:
    # a worker keeps the parsed scene between episodes (it is only read)
    return occluded_and_clear(load_scene(SCENE))


def target_of(seed: int) -> str:
    """The item episode ``seed`` orders (drawn from the seed alone)."""
    occluded, clear = _pools()
    return choose_target(np.random.default_rng(seed), occluded, clear)


def run_episode(seed: int, target: str, store: str | None = None, detector: str = "oracle") -> dict:
    """One order; with ``store`` the KB is mirrored into that store (``kb.store``);
    ``detector`` names the perception's detector (``benchmarks/classify.py`` runs ``svm``)."""
    started = time.perf_counter()
    with Engine(SCENE, seed=seed, faults=FAULTS, store=store, detector=detector) as engine:
        engine.post_goal(f"(on {target} {COUNTER})")
        report = engine.run(until_idle=False)
        events = engine.store.written if engine.store is not None else None
    return {
        "seed": seed, "target": target, "detector": detector, "success": report.success, "status": report.status,
        "message": report.message,
        "replans": len(report.replans), "actions": len(report.actions), "digest": report.digest(),
        "wall_s": time.perf_counter() - started, "components": dict(report.timings),
        "worker": os.getpid(),  # which process ran it: a Ray worker runs episode after episode, warm
        **({"store_writes": events} if store is not None else {}),
    }


def fulfillment_episode(task: dict) -> dict:
    """The runner's episode function: task ``{"seed": s}`` (``"target"``, ``"store"``,
    ``"detector"`` optional)."""
    seed = int(task["seed"])
    return run_episode(seed, task.get("target") or target_of(seed), task.get("store"), task.get("detector", "oracle"))


def warm_up() -> None:
    """What a worker loads once before its episodes (the runner's ``warm_up``): the
    planners' engine list, the parsed domain, the scene, SWI-Prolog and PyBullet, by building
    one Engine and closing it. Episodes after it give the same digests (only read caches)."""
    _pools()
    Engine(SCENE, seed=0, faults=FAULTS).close()

