"""Reproduce Table 2 of the paper: Knowledge Manager query processing time.

Grocery world: 2 shelves (display_1, storage_1, 3 levels each), a counter, a robot with a
hand, 30 perceived items. Six query types with all arguments variable (as in the paper):
instance_of(X, C), empty_hand(H), open_hand(H), close_hand(H), on_physical(A, B),
grasped_by(O, H), and all six at once; then on_physical(Top, Shelf) enumeration at 100,
1,000 and 10,000 objects, and the peak RSS with 10,000 objects loaded.

    python benchmarks/kb_queries.py           # table
    python benchmarks/kb_queries.py --json    # one JSON object
"""

from __future__ import annotations

import argparse
import json
import math
import re
import statistics
import sys
import time

import numpy as np
import psutil

from kb import KnowledgeBase
from core.geometry import Pose

PAPER_MS = {"type": 12.0, "empty_hand": 39.3, "open_hand": 32.8, "close_hand": 34.0,
            "on_physical": 15.9, "grasped_by": 57.0, "all_six": 191.0}
QUERIES = {
    "type": ("instance_of", "X", "C"),
    "empty_hand": ("empty_hand", "H"),
    "open_hand": ("open_hand", "H"),
    "close_hand": ("close_hand", "H"),
    "on_physical": ("on_physical", "A", "B"),
    "grasped_by": ("grasped_by", "O", "H"),
}
CLASSES = {"CoffeeCan": (0.07, 0.07, 0.12), "CookieBox": (0.05, 0.15, 0.2), "SnackCan": (0.08, 0.08, 0.15),
           "JuiceBottle": (0.07, 0.07, 0.22), "TeaBox": (0.06, 0.12, 0.08), "SodaCan": (0.066, 0.066, 0.12)}
LEVELS = [0.45, 0.85, 1.25]


def build_world(n_items: int, *, seed: int = 0, width: float = 1.0) -> KnowledgeBase:
    """Items spread over the levels of both shelves (grid, seeded jitter), one held by the hand."""
    rng = np.random.default_rng(seed)
    kb = KnowledgeBase(loader="rdflib")
    shelves = {"display_1": (2.0, 0.0), "storage_1": (-2.0, 0.0)}
    for id, (x, y) in shelves.items():
        kb.add_furniture(id, "Shelf", pose=Pose.from_xyz_yaw(x, y, 0, 0.0 if x > 0 else math.pi),
                         size=(0.4, width, 1.4), levels=LEVELS)
    kb.add_furniture("counter_1", "Counter", pose=Pose.from_xyz_yaw(0, 2.5, 0, math.pi / 2), size=(0.6, 1.2, 0.9))
    kb.add_robot("robot_1", hand="hand_1", base_pose=Pose.from_xyz_yaw(2.8, 0, 0, math.pi))
    names = list(CLASSES)
    per_row = max(1, int(width / 0.1))
    for i in range(n_items):
        cls = names[i % len(names)]
        size = CLASSES[cls]
        shelf = "display_1" if i % 2 == 0 else "storage_1"
        slot = i // 2
        level = LEVELS[slot % 3]
        column, row = (slot // 3) % per_row, (slot // 3) // per_row
        fx = shelves[shelf][0]
        x = fx + 0.15 - 0.1 * (row % 4)
        y = -width / 2 + 0.05 + 0.1 * column + rng.uniform(-0.005, 0.005)
        id = f"{re.sub(r'(?<!^)(?=[A-Z])', '_', cls).lower()}_{i}"
        kb.add_item(id, cls, size=size, mass=0.3, believed_at=shelf)
        kb.perceive(id, cls, Pose.from_xyz_yaw(x, y, level + size[2] / 2), size, time=1.0)
    return kb


def measure(fn, repeats: int) -> list[float]:
    fn()  # warm-up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append((time.perf_counter() - start) * 1000.0)
    return times


def summary(times: list[float]) -> dict[str, float]:
    return {"median_ms": round(statistics.median(times), 4), "p95_ms": round(float(np.percentile(times, 95)), 4)}


def run(repeats: int = 300, progress=None) -> dict:
    kb = build_world(30)
    kb.grasped("coffee_can_0", "hand_1", time=2.0)
    kb.set_hand(True, 0.065, time=2.0)
    result: dict = {"queries": {}, "scaling": {}}
    for name, query in QUERIES.items():
        result["queries"][name] = summary(measure(lambda q=query: kb.ask(*q), repeats))
        progress and progress(name)
    result["queries"]["all_six"] = summary(measure(lambda: [kb.ask(*q) for q in QUERIES.values()], repeats))
    progress and progress("all_six")
    kb.close()
    for n in (100, 1000, 10000):
        big = build_world(n, width=max(1.0, n / 150))
        times = measure(lambda b=big: b.ask("on_physical", "Top", "display_1"), 30 if n < 10000 else 10)
        result["scaling"][str(n)] = round(statistics.median(times), 3)
        if n == 10000:
            result["peak_rss_mb"] = round(peak_rss_mb(), 1)
        big.close()
        progress and progress(f"scaling {n}")
    return result


def peak_rss_mb() -> float:
    try:
        import resource

        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    except ImportError:  # not on Linux
        return psutil.Process().memory_info().rss / 2**20


def table(result: dict) -> str:
    lines = [f"{'query':<12} {'median ms':>10} {'p95 ms':>9} {'paper ms':>9} {'speed-up':>9}"]
    for name, stats in result["queries"].items():
        paper = PAPER_MS[name]
        lines.append(f"{name:<12} {stats['median_ms']:>10.4f} {stats['p95_ms']:>9.4f} {paper:>9.1f} "
                     f"{paper / max(stats['median_ms'], 1e-9):>8.0f}x")
    lines.append("")
    lines.append("on_physical(Top, display_1) enumeration")
    for n, ms in result["scaling"].items():
        lines.append(f"  {int(n):>6} objects: {ms:8.3f} ms")
    lines.append(f"peak RSS with 10,000 objects: {result['peak_rss_mb']:.1f} MB")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    parser.add_argument("--repeats", type=int, default=300)
    parser.add_argument("--plot", metavar="FILE", help="save a bar chart of the median query times")
    args = parser.parse_args(argv)
    try:
        from tqdm import tqdm

        bar = tqdm(total=len(QUERIES) + 4, file=sys.stderr, leave=False)
        progress = lambda label: (bar.set_description(label), bar.update(1))  # noqa: E731
    except ImportError:
        bar, progress = None, None
    result = run(args.repeats, progress)
    if bar is not None:
        bar.close()
    if args.plot:
        plot(result, args.plot)
    print(json.dumps(result) if args.json else table(result))
    return 0


def plot(result: dict, path: str) -> None:
    """Median per query type beside the paper's Table 2 (log scale)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(result["queries"])
    figure, axis = plt.subplots(figsize=(7, 3.5))
    positions = np.arange(len(names))
    axis.bar(positions - 0.2, [result["queries"][n]["median_ms"] for n in names], 0.4, label="knowplan (median)")
    axis.bar(positions + 0.2, [PAPER_MS[n] for n in names], 0.4, label="paper Table 2 (mean)")
    axis.set_xticks(positions, names, rotation=20)
    axis.set_yscale("log")
    axis.set_ylabel("ms")
    axis.legend()
    figure.tight_layout()
    figure.savefig(path)


if __name__ == "__main__":
    sys.exit(main())
