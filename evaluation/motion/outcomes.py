"""What one judged arm-motion query did, and the figures over many of them.

A query's ``Outcome`` says whether every segment returned a path (claimed) and whether the
judge passed them all (validated); ``summary`` turns a list of them into the per-(planner,
set) figures of ``benchmarks/arm_motion.py``; ``path_ratio`` compares two planners' lengths on
the queries both got validated. ``query_seed`` is the seed every planner gets for a query's
repetition, so a query is reproduced from its name and repetition.
"""

from __future__ import annotations

import math
import statistics
import zlib
from dataclasses import dataclass

SUMMARY_FIELDS = ("success_validated", "success_claimed", "median_s", "p95_s", "path_rad", "checks_per_s")


@dataclass
class Outcome:
    """One query planned once: did every segment return a path, did the judge pass them all."""

    key: str  # "query name #rep"
    claimed: bool
    validated: bool
    seconds: float
    checks: int
    length_rad: float


def query_seed(name: str, rep: int) -> int:
    return 1000 * rep + zlib.crc32(name.encode()) % 997


def _p95(values):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, math.ceil(0.95 * len(ordered)) - 1)]


def summary(outcomes: list[Outcome]) -> dict:
    """The per-(planner, set) figures; ``path_rad`` is None when no path validated."""
    if not outcomes:
        return {key: None for key in SUMMARY_FIELDS} | {"queries": 0}
    seconds = [o.seconds for o in outcomes]
    checks = [o.checks for o in outcomes]
    lengths = [o.length_rad for o in outcomes if o.validated]
    return {
        "success_validated": sum(o.validated for o in outcomes) / len(outcomes),
        "success_claimed": sum(o.claimed for o in outcomes) / len(outcomes),
        "median_s": statistics.median(seconds),
        "p95_s": _p95(seconds),
        "path_rad": statistics.median(lengths) if lengths else None,
        "checks_per_s": sum(checks) / sum(seconds) if sum(seconds) else 0.0,
        "queries": len(outcomes),
        "median_checks": statistics.median(checks),
        "p95_checks": _p95(checks),
        "not_validated": [o.key for o in outcomes if not o.validated],
    }


def path_ratio(ours: list[Outcome], peer: list[Outcome]) -> float | None:
    """Median of our path length over the peer's, over the queries (and seeds) both got validated."""
    theirs = {o.key: o.length_rad for o in peer if o.validated and o.length_rad > 0}
    ratios = [o.length_rad / theirs[o.key] for o in ours if o.validated and o.key in theirs]
    return statistics.median(ratios) if ratios else None
