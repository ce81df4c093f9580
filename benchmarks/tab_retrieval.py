"""Backward retrieval latency of the Test Action Bank at 10 / 1,000 / 100,000 taught tasks.

    .venv/bin/python benchmarks/tab_retrieval.py [--json] [--queries 200]

The thesis's TAB (``init=True``) in a temporary SQLite file is grown with generated taught
tasks in the "pass" tree (random recursive forests under random existing tasks, seeded), each
with a clue word of its own; at each size the median milliseconds of ``retrieve`` over the
same mix of queries (generated clues of random taught tasks and the thesis's "hamburger") is
printed (``evaluation/tab_retrieval.py``). Target: <= 5 ms at 100,000 tasks.
"""

from __future__ import annotations

import argparse
import json
import os

from evaluation.tab_retrieval import retrieval_ms


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--queries", type=int, default=200)
    arguments = parser.parse_args()
    figures = retrieval_ms(queries=arguments.queries)
    load = round(os.getloadavg()[0], 2)  # the figures scale with the machine's load, not the tree
    if arguments.json:
        print(json.dumps({"retrieval_ms": figures, "load_average_1min": load}))
        return
    for size, milliseconds in figures.items():
        print(f"retrieve at {int(size):>7,} taught tasks: median {milliseconds:.3f} ms")
    print(f"load average (1 min) at the end: {load}")


if __name__ == "__main__":
    main()
