"""End-to-end fulfillment with faults on: 50 seeded episodes of a random order.

Each episode builds the grocery store anew from its seed, orders one item from the
display to the counter (one target in three is an occluded one; only items the gripper
can hold are ordered: for a wider one NO_GRASP is the right answer), and runs the whole
stack: perception, KB, task planning, TMI, OMPL, PyBullet. Faults: pose noise sigma
1 cm, grasp slip probability 0.1, base slip up to 5 cm.

    .venv/bin/python benchmarks/fulfillment.py [--episodes 50] [--json] [--plot FILE]
        [--ray auto|HOST:PORT] [--cpus N] [--out FILE.jsonl | --resume FILE.jsonl]

Every episode prints a digest of its actions and causes (``ExecutionReport.digest``); the
first ``--check-repeat`` episodes (default 5) are run a second time and ``reproducible``
says whether every digest came out the same (limits count work, not seconds).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import resource
import statistics
import sys

import numpy as np

from evaluation.fulfillment import (COUNTER, DISPLAY, FAULTS, choose_target, fulfillment_episode,  # noqa: F401
                                    occluded_and_clear, run_episode, too_wide)
from knowplan.episodes import add_runner_arguments, main_of, report_crashed, run_episodes, runner_options
from knowplan.report import COMPONENTS
from sim import load_scene

def summarise(episodes: list[dict], not_ordered: list[str], repeats: list[dict]) -> dict:
    digests = {e["seed"]: e["digest"] for e in episodes}
    return {
        "episodes": len(episodes),
        "digest": hashlib.sha256(" ".join(e["digest"] for e in episodes).encode()).hexdigest()[:16],
        "episode_digests": digests,
        "reproducible": all(r["digest"] == digests[r["seed"]] for r in repeats) if repeats else None,
        "repeated_seeds": [r["seed"] for r in repeats],
        "not_ordered_too_wide": not_ordered,
        "success_rate": sum(e["success"] for e in episodes) / len(episodes),
        "replans_mean": statistics.fmean(e["replans"] for e in episodes),
        "median_wall_s": statistics.median(e["wall_s"] for e in episodes),
        "components_s": {c: statistics.median(e["components"].get(c, 0.0) for e in episodes) for c in COMPONENTS},
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
        "failed": [{"seed": e["seed"], "target": e["target"], "status": e["status"], "message": e["message"]}
                   for e in episodes if not e["success"]],
    }


def plot(episodes: list[dict], path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axis = plt.subplots(figsize=(7, 3.5))
    bottoms = np.zeros(len(episodes))
    for component in COMPONENTS:
        values = np.array([e["components"].get(component, 0.0) for e in episodes])
        axis.bar(range(len(episodes)), values, bottom=bottoms, label=component)
        bottoms += values
    axis.set_xlabel("episode (seed)")
    axis.set_ylabel("seconds")
    axis.set_title("Fulfillment: time per component per order")
    axis.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=0, help="seed of the first episode")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--plot", help="save a plot of time per component per episode")
    parser.add_argument("--check-repeat", type=int, default=5,
                        help="run this many first episodes twice and compare their digests (0: off)")
    add_runner_arguments(parser)
    arguments = parser.parse_args(argv)

    scene = load_scene("grocery")
    occluded, clear = occluded_and_clear(scene)
    tasks = [{"seed": seed, "target": choose_target(np.random.default_rng(seed), occluded, clear)}
             for seed in range(arguments.seed, arguments.seed + arguments.episodes)]
    run = run_episodes(fulfillment_episode, tasks, **runner_options(arguments))
    episodes = run.rows
    # the repeats run where the episodes ran, under other keys (a repeat is not resumed)
    again = [{"seed": e["seed"], "target": e["target"]} for e in episodes[:arguments.check_repeat]]
    repeats = run_episodes(fulfillment_episode, again, ray=arguments.ray, num_cpus=arguments.cpus,
                           desc="repeat").rows if again else []
    report_crashed(run)
    summary = summarise(episodes, too_wide(scene), repeats)
    summary["crashed"] = [entry["key"] for entry in run.crashed]
    if arguments.plot:
        plot(episodes, arguments.plot)
    if arguments.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(f"episodes           {summary['episodes']}")
    print(f"success rate       {summary['success_rate']:.2f}")
    print(f"replans / episode  {summary['replans_mean']:.2f}")
    print(f"median wall s      {summary['median_wall_s']:.2f}")
    for component, seconds in summary["components_s"].items():
        print(f"  {component:<16} {seconds:.2f} s (median)")
    print(f"peak RSS MB        {summary['peak_rss_mb']:.0f}")
    print(f"digest             {summary['digest']}")
    print(f"reproducible       {summary['reproducible']} (seeds {summary['repeated_seeds']} run twice)")
    for seed, digest in summary["episode_digests"].items():
        print(f"  seed {seed:>3} digest {digest}")
    print(f"not ordered        {', '.join(summary['not_ordered_too_wide']) or '-'} (wider than the gripper opens)")
    for failure in summary["failed"]:
        print(f"  failed: seed {failure['seed']} target {failure['target']}: {failure['status']} - "
              f"{failure['message']}")
    return 0


if __name__ == "__main__":
    sys.exit(main_of(main))
