"""Planning time of the fulfillment domain with 10, 30, 100 and 300 items, per engine.

Each call (problem building + engine) runs in a child process with a hard wall-clock
limit, so an engine that ignores UP's timeout reports null instead of hanging.
States are generated with a seeded generator: items on the display and the storage,
half of them located, a few occluded; the goal delivers one not-yet-located item.

    .venv/bin/python benchmarks/task_planning.py --json
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
import time

import numpy as np

from planners.task import SymbolicState, TaskPlanner

SIZES = (10, 30, 100, 300)
ENGINES = ("fast-downward", "pyperplan")


def make_state(n_items: int, rng: np.random.Generator) -> SymbolicState:
    """A grocery state with ``n_items`` items (item_0 is the target, believed at the display)."""
    state = SymbolicState()
    state.add_object("robot_1", "robot")
    for place in ("counter_1", "display_1", "storage_1"):
        state.add_object(place, "place")
        state.add("has_space", place)
        state.add("can_approach", place)
    state.add("robot_at", "robot_1", "counter_1")
    state.add("hand_empty", "robot_1")
    items = [f"item_{k}" for k in range(n_items)]
    for k, item in enumerate(items):
        state.add_object(item, "item")
        place = "display_1" if rng.random() < 0.6 else "storage_1"
        if k > 0 and rng.random() < 0.5:
            state.add("on", item, place)
            state.add("can_approach", item)
        else:
            state.add("candidate", item, "display_1" if k == 0 else place)
        state.add("next_in_way", item, item)
    return state


def _one_call(engine: str, n_items: int, seed: int, prune: bool, queue: mp.Queue) -> None:
    planner = TaskPlanner("fulfillment", engine=engine, time_limit=60.0, prune=prune)
    state = make_state(n_items, np.random.default_rng(seed))
    started = time.perf_counter()
    planner.plan(state, "(on item_0 counter_1)")
    queue.put(time.perf_counter() - started)


def time_call(engine: str, n_items: int, seed: int, limit: float, prune: bool = True) -> float | None:
    """Seconds for one plan() call, or None when it exceeds ``limit`` or fails."""
    queue: mp.Queue = mp.Queue()
    process = mp.get_context("fork").Process(target=_one_call, args=(engine, n_items, seed, prune, queue))
    process.start()
    process.join(limit)
    if process.is_alive():
        process.kill()
        process.join()
        return None
    return queue.get() if not queue.empty() else None


def run(engines=ENGINES, sizes=SIZES, *, repeats: int = 3, limit: float = 60.0, seed: int = 0, prune: bool = True) -> dict:
    """Median seconds per engine and size (None = timeout/failure)."""
    from tqdm import tqdm

    results: dict[str, dict[str, float | None]] = {}
    with tqdm(total=len(engines) * len(sizes) * repeats, file=sys.stderr, desc="task planning") as bar:
        for engine in engines:
            results[engine] = {}
            for n in sizes:
                times = []
                for r in range(repeats):
                    times.append(time_call(engine, n, seed + r, limit, prune))
                    bar.update()
                    if times[-1] is None:
                        bar.update(repeats - r - 1)
                        break
                results[engine][str(n)] = None if None in times else round(float(np.median(times)), 4)
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--engines", nargs="+", default=list(ENGINES))
    parser.add_argument("--sizes", nargs="+", type=int, default=list(SIZES))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--limit", type=float, default=60.0, help="seconds per call before it counts as a timeout")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-prune", action="store_true", help="plan over every item (no relevance pruning)")
    parser.add_argument("--plot", metavar="FILE", help="save a plot of planning time against the number of items")
    args = parser.parse_args()
    results = run(args.engines, args.sizes, repeats=args.repeats, limit=args.limit, seed=args.seed, prune=not args.no_prune)
    if args.plot:
        plot(results, args.plot)
    if args.json:
        print(json.dumps(results))
        return
    print(f"{'engine':<16}" + "".join(f"{n:>10}" for n in args.sizes))
    for engine, row in results.items():
        print(f"{engine:<16}" + "".join(f"{'timeout' if v is None else f'{v:.3f}':>10}" for v in row.values()))


def plot(results: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axis = plt.subplots(figsize=(6, 3.5))
    for engine, row in results.items():
        points = [(int(n), t) for n, t in row.items() if t is not None]
        axis.plot([n for n, _ in points], [t for _, t in points], marker="o", label=engine)
    axis.set_xscale("log")
    axis.set_xlabel("items")
    axis.set_ylabel("planning time (s)")
    axis.legend()
    figure.tight_layout()
    figure.savefig(path)


if __name__ == "__main__":
    main()
