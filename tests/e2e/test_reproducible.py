"""A seeded run is reproducible: every limit counts work, not seconds, and each
motion and IK query's seed comes from (episode seed, action index, try, query), so the
same episode gives the same actions, causes and poses on an idle and on a busy machine.
"""

from __future__ import annotations

import contextlib
import subprocess
import sys

import numpy as np
import pytest

from knowplan.engine import Engine

FAULTS = {"pose_noise_m": 0.01, "grasp_slip_probability": 0.1, "base_slip_max_m": 0.05}
_HOG = "import time\nend = time.time() + 300\nwhile time.time() < end:\n    pass\n"


def _episode(seed: int, target: str) -> tuple[str, list, dict]:
    """One fulfillment order with the benchmark's faults: its digest, its actions with
    their causes, and the final believed poses (items and the robot's base)."""
    with Engine("grocery", seed=seed, faults=FAULTS) as engine:
        engine.post_goal(f"(on {target} counter_1)")
        report = engine.run(until_idle=False)
        kb = engine.kb
        poses = {name: kb.pose_of(name) for name in kb.individuals("Item") + [engine.scene.robot.id]}
    steps = [(a.action, a.cause) for a in report.actions]
    return report.digest(), steps, {k: np.r_[p.position, p.orientation] for k, p in poses.items() if p is not None}


def _same_poses(first: dict, second: dict) -> bool:
    return first.keys() == second.keys() and all(np.allclose(first[k], second[k], atol=1e-6, rtol=0) for k in first)


@contextlib.contextmanager
def cpu_hogs(count: int = 2):
    """``count`` busy processes (one per core) while the block runs."""
    hogs = [subprocess.Popen([sys.executable, "-c", _HOG]) for _ in range(count)]
    try:
        yield hogs
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()


@pytest.mark.parametrize(("seed", "target"), [(0, "cereal_box_1"), (1, "coffee_can_1"), (2, "tea_box_1")])
def test_a_seeded_episode_repeats_exactly(seed, target):
    first = _episode(seed, target)
    second = _episode(seed, target)
    assert first[1] == second[1]
    assert first[0] == second[0]
    assert _same_poses(first[2], second[2])


def test_a_seeded_episode_is_the_same_beside_a_cpu_hog():
    alone = _episode(4, "cookie_box_1")
    with cpu_hogs() as hogs:
        busy = _episode(4, "cookie_box_1")
        assert all(hog.poll() is None for hog in hogs)  # the machine was busy all along
    assert alone[1] == busy[1]
    assert alone[0] == busy[0]
    assert _same_poses(alone[2], busy[2])
