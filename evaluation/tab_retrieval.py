"""Backward retrieval latency of the Test Action Bank as it grows to many taught tasks.

The thesis's TAB (``init=True``) in a temporary SQLite file is grown with generated taught
tasks in the "pass" tree (random recursive forests under random existing tasks, seeded), each
with a clue word of its own; at each size ``retrieval_ms`` measures the median milliseconds of
``retrieve`` over the same mix of queries (generated clues of random taught tasks and the
thesis's "hamburger"). Used by ``benchmarks/tab_retrieval.py`` and ``benchmarks/commands.py``.
"""

from __future__ import annotations

import random
import statistics
import tempfile
import time
from pathlib import Path

from tab.bank import TestActionBank

ANCHORS_PER_GROWTH = 20  # teach_tree calls per growth step (each opens one gap)


def _forest(rng: random.Random, first_number: int, count: int) -> list[dict]:
    """A random recursive forest of ``count`` taught tasks numbered from ``first_number``."""
    nodes = []
    roots = []
    for offset in range(count):
        number = first_number + offset
        node = {"name": f"taught task {number}", "clues": [f"clue{number}"], "children": []}
        parent_position = rng.randrange(-1, len(nodes)) if nodes else -1
        (roots if parent_position < 0 or rng.random() < 0.05 else nodes[parent_position]["children"]).append(node)
        nodes.append(node)
    return roots


def grow(bank: TestActionBank, rng: random.Random, first_number: int, count: int) -> None:
    """Add ``count`` generated tasks to the pass tree under random existing tasks."""
    existing = [task.idx for task in bank.tasks("pass")]
    shares = [count // ANCHORS_PER_GROWTH] * ANCHORS_PER_GROWTH
    shares[0] += count - sum(shares)
    for share in shares:
        if share:
            bank.teach_tree(rng.choice(existing), _forest(rng, first_number, share))
            first_number += share


def median_retrieval_ms(bank: TestActionBank, rng: random.Random, taught: int, queries: int) -> float:
    words = [f"clue{rng.randrange(taught)}" for _ in range(queries - queries // 10)] + ["hamburger"] * (queries // 10)
    for word in words[:5]:  # warm the page cache and the statement cache
        bank.retrieve("pass", [word])
    times = []
    for word in words:
        start = time.perf_counter()
        bank.retrieve("pass", [word])
        times.append((time.perf_counter() - start) * 1000.0)
    return statistics.median(times)


def retrieval_ms(sizes=(10, 1000, 100000), *, queries: int = 200, seed: int = 0) -> dict[str, float]:
    """Median ms of ``retrieve`` with the pass tree grown to each number of taught tasks."""
    rng = random.Random(seed)
    figures: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as folder:
        with TestActionBank(Path(folder) / "tab.sqlite", init=True) as bank:
            taught = 0
            for size in sorted(sizes):
                grow(bank, rng, taught, size - taught)
                taught = size
                figures[str(size)] = round(median_retrieval_ms(bank, rng, taught, queries), 3)
    return figures
