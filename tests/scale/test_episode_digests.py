"""Identical outcomes wherever an episode runs: three seeded fulfillment episodes (faults
on) give the same digests serially in this process and as Ray tasks on a 2-CPU local Ray."""

from __future__ import annotations

from evaluation.fulfillment import fulfillment_episode
from knowplan.episodes import run_episodes

SEEDS = (0, 1, 2)


def test_serial_and_ray_digests_agree(local_ray):
    tasks = [{"seed": seed} for seed in SEEDS]
    serial = run_episodes(fulfillment_episode, tasks, progress=False)
    on_ray = run_episodes(fulfillment_episode, tasks, ray="auto", progress=False)
    assert on_ray.crashed == [] and on_ray.where == "ray:auto"
    assert [row["seed"] for row in on_ray.rows] == list(SEEDS)
    assert [row["digest"] for row in serial.rows] == [row["digest"] for row in on_ray.rows]
    assert [row["target"] for row in serial.rows] == [row["target"] for row in on_ray.rows]
