"""Scale-out: fulfillment episodes serially and on Ray, a long run, and the shared store.

1. ``--episodes N`` fulfillment episodes (``evaluation.fulfillment``) serially in this
   process, then on a local Ray with 1 and with 2 workers: seconds of the episodes once the
   process or workers are warm (``fulfillment.warm_up`` first, timed apart as ``warm_s``),
   speed-up of 2 workers over serial, and whether every episode's digest is the same.
2. ``--long N`` episodes (default 0: skipped, so ``make bench`` stays short) through the
   same runner (``--ray``, default a local Ray with every core): success rate with its 95 %
   Wilson interval, crashed episodes. ``--full`` is the issue's whole measurement in one
   command: ``--episodes 16 --long 500`` (about an hour on an idle 2-core machine; 16, not 8,
   because with 8 episodes of unequal length on 2 workers the longest one bounds the speed-up).
3. The store (``kb.store``) on an ``oxigraph serve`` endpoint started here: events written
   per second by one KB, sync latency between two KBs attached to the endpoint (A perceives,
   B syncs; median and p95 of the time until B's KB has it), and the on-disk size of
   ``--store-episodes K`` fulfillment episodes, each mirrored into a store of its own.

    .venv/bin/python benchmarks/scale.py [--episodes 4] [--long 0] [--store-episodes 3]
        [--ray auto|HOST:PORT] [--out FILE] [--full] [--json]

On a cluster: start Ray there (``ray start --head`` on one node, ``ray start --address
HEAD:6379`` on the others, knowplan installed on each) and pass ``--ray HEAD:6379``; the
serial/1/2-worker comparison always runs on a local Ray of this machine.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from core.geometry import Pose
from evaluation.fulfillment import fulfillment_episode, warm_up
from evaluation.oxigraph_server import OxigraphServer
from kb.knowledge_base import KnowledgeBase
from kb.store import open_store
from knowplan.episodes import main_of, run_episodes, start_ray


def wilson(successes: int, n: int, z: float = 1.959964) -> list[float]:
    """95 % Wilson score interval of a success rate."""
    if n == 0:
        return [0.0, 1.0]
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return [max(0.0, centre - half), min(1.0, centre + half)]


def compare(episodes: int, seed: int) -> dict:
    """Serial, Ray with 1 worker, Ray with 2 workers: seconds of the episodes after the
    warm-up (and of the warm-up), and the digests."""
    import ray

    tasks = [{"seed": s} for s in range(seed, seed + episodes)]
    serial = run_episodes(fulfillment_episode, tasks, desc="serial", warm_up=warm_up)
    figures = {"serial_s": serial.wall_s - serial.warm_s, "ray_s": {}, "warm_s": {"serial": serial.warm_s}}
    digests = {"serial": [row["digest"] for row in serial.rows]}
    for workers in (1, 2):
        # each worker count on a Ray of its own size (its start-up is not counted)
        start_ray("auto", num_cpus=workers)
        try:
            run = run_episodes(fulfillment_episode, tasks, ray="auto", desc=f"ray x{workers}", warm_up=warm_up)
            figures["ray_s"][str(workers)] = run.wall_s - run.warm_s
            figures["warm_s"][f"ray{workers}"] = run.warm_s
            figures.setdefault("workers_used", {})[str(workers)] = len({row.get("worker") for row in run.rows})
            digests[f"ray{workers}"] = [row["digest"] for row in run.rows] + [f"crashed {c['key']}" for c in run.crashed]
        finally:
            ray.shutdown()
    figures["speedup_2"] = figures["serial_s"] / figures["ray_s"]["2"]
    figures["identical"] = len({tuple(d) for d in digests.values()}) == 1
    figures["episodes"] = episodes
    return figures


def long_run(episodes: int, seed: int, address: str | None, out: str | None) -> dict:
    run = run_episodes(fulfillment_episode, [{"seed": s} for s in range(seed, seed + episodes)],
                       ray=address, out=out, resume=out if out and Path(out).exists() else None, desc="long run")
    wins = sum(bool(row["success"]) for row in run.rows)
    total = len(run.rows) + len(run.crashed)
    return {"episodes": total, "success": wins / total if total else None, "ci95": wilson(wins, total),
            "crashed": [entry["key"] for entry in run.crashed], "wall_s": run.wall_s, "where": run.where}


def _kb(robot: str) -> KnowledgeBase:
    kb = KnowledgeBase(loader="rdflib")
    kb.add_furniture("shelf_1", "Shelf", pose=Pose.from_xyz_yaw(0, 0, 0, 0), size=(0.4, 0.8, 1.2), levels=(0.3, 0.8))
    kb.add_item("coffee_can_1", "CoffeeCan", size=(0.07, 0.07, 0.12))
    kb.add_robot(robot, hand=f"{robot}_hand", time=0.0)
    return kb


def store_figures(events: int, syncs: int, store_episodes: int, scratch: Path) -> dict:
    """Events per second into the endpoint, A->B sync latency, store size of episodes."""
    with OxigraphServer(scratch / "served") as server:
        writer, reader = _kb("robot_1"), _kb("robot_2")
        store_a, store_b = open_store(server.url), open_store(server.url)
        store_a.attach(writer, source="robot_1")
        store_b.attach(reader, source="robot_2")
        started = time.perf_counter()
        for k in range(events):
            writer.perceive("coffee_can_1", None, Pose.from_xyz_yaw(0.1, 0.001 * k, 0.86), None, 1.0, 1.0 + k)
        events_per_s = events / (time.perf_counter() - started)
        store_b.sync()
        latencies, missed = [], 0
        for k in range(syncs):
            stamp = 10_000.0 + k
            started = time.perf_counter()
            writer.perceive("coffee_can_1", None, Pose.from_xyz_yaw(0.2, 0.001 * k, 0.86), None, 1.0, stamp)
            store_b.sync()
            latencies.append((time.perf_counter() - started) * 1000.0)
            missed += reader.belief("coffee_can_1")["time"] != stamp  # B must have it after one sync
        for store, kb in ((store_a, writer), (store_b, reader)):
            store.close()
            kb.close()
    sizes, writes = [], []
    for k in range(store_episodes):
        path = scratch / f"episode_{k}"
        row = fulfillment_episode({"seed": k, "store": str(path)})
        writes.append(row["store_writes"])
        sizes.append(sum(f.stat().st_size for f in path.rglob("*") if f.is_file()))
    return {"events_per_s": events_per_s,
            "sync_ms": {"median": statistics.median(latencies), "p95": sorted(latencies)[int(0.95 * (len(latencies) - 1))],
                        "samples": len(latencies), "missed": missed},
            "store_episodes": {"episodes": store_episodes, "bytes": sum(sizes), "writes": sum(writes),
                               "bytes_per_episode": statistics.fmean(sizes) if sizes else None}}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=4, help="episodes of the serial / 1 / 2 worker comparison")
    parser.add_argument("--long", type=int, default=0, help="episodes of the long run (default 0: skipped)")
    parser.add_argument("--ray", default="auto", help="where the long run runs: auto (local, every core) or HOST:PORT")
    parser.add_argument("--out", help="JSON Lines file of the long run (an existing one is resumed)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--events", type=int, default=500, help="perception events written for events_per_s")
    parser.add_argument("--syncs", type=int, default=100, help="A->B sync samples")
    parser.add_argument("--store-episodes", type=int, default=3)
    parser.add_argument("--full", action="store_true",
                        help="the issue's measurement: --episodes 16 --long 500 (about an hour on 2 idle cores)")
    parser.add_argument("--json", action="store_true")
    arguments = parser.parse_args(argv)
    if arguments.full:
        arguments.episodes, arguments.long = max(arguments.episodes, 16), 500
    loads = {"start": os.getloadavg()[0]}  # on a shared machine the seconds are partly other work's
    figures = compare(arguments.episodes, arguments.seed) if arguments.episodes else {}
    if arguments.long:
        figures["episodes_long"] = long_run(arguments.long, arguments.seed, arguments.ray, arguments.out)
        if arguments.long == 500:
            figures["episodes_500"] = figures["episodes_long"]
    with tempfile.TemporaryDirectory(prefix="kp_scale_") as scratch:
        figures.update(store_figures(arguments.events, arguments.syncs, arguments.store_episodes, Path(scratch)))
    figures["load_average"] = {**loads, "end": os.getloadavg()[0], "cores": os.cpu_count()}
    if arguments.json:
        print(json.dumps(figures, indent=2))
        return 0
    for name, value in figures.items():
        print(f"{name:<16} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main_of(main))
