"""Identical outcomes wherever an episode runs: three seeded fulfillment episodes (faults
on) give the same digests serially in this process and as Ray tasks on a 2-CPU local Ray,
both runs at the same time (an episode's outcome does not depend on what else runs). Three
tasks on two workers: one worker runs two episodes, the second with what the first loaded
(a warm worker: the parsed domain, the imported planners) - its digest must not change.

The seeds are three short orders (six actions each: no item in the way), so the test costs
about three episodes' time, not the 26-action ones of seeds 2 and 3."""

from __future__ import annotations

import threading

from evaluation.fulfillment import fulfillment_episode
from knowplan.episodes import run_episodes

SEEDS = (4, 5, 6)


def test_serial_and_ray_digests_agree(local_ray):
    tasks = [{"seed": seed} for seed in SEEDS]
    on_ray = {}
    beside = threading.Thread(target=lambda: on_ray.update(
        run=run_episodes(fulfillment_episode, tasks, ray="auto", progress=False)))
    beside.start()
    serial = run_episodes(fulfillment_episode, tasks, progress=False)
    beside.join()
    run = on_ray["run"]
    assert run.crashed == [] and run.where == "ray:auto"
    assert [row["seed"] for row in run.rows] == list(SEEDS) == [row["seed"] for row in serial.rows]
    assert [row["digest"] for row in serial.rows] == [row["digest"] for row in run.rows]
    assert [row["target"] for row in serial.rows] == [row["target"] for row in run.rows]
    assert all(row["success"] for row in serial.rows)
    assert len({row["worker"] for row in run.rows}) <= 2  # three episodes, at most two warm worker processes
