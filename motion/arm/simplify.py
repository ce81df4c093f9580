"""Shorter arm paths: shortcutting to convergence within a count of checks, and a planner
``range`` from the query's scale.

One shortcut pass leaves RRT's paths ~15 % longer than a smoothed peer's. Passes
of random shortcuts (OMPL's ``partialShortcutPath``), vertex reduction and close-vertex
collapse are repeated until a pass shortens the path by no more than ``MIN_GAIN`` of its
length, at most ``SIMPLIFY_PASSES`` passes and ``SIMPLIFY_MAX_CHECKS`` validity checks
(a ``CheckBudget`` of its own: past it a check is refused, which only leaves a shortcut
untaken). Never seconds: OMPL's time-bounded ``simplify`` is not reproducible, while a
count is, under the seed (the simplifier's RNG is created after ``seed_ompl``). Every
operation keeps or shortens the path (a shortcut is taken only when it is shorter, and
removing a vertex cannot lengthen a polyline), so each pass is no longer than the last.

The simplifier's checks are OMPL's discrete motion checks: they only propose; the caller
certifies the result (``motion.certify``) before it returns it.

>>> planner_range(0.49, default=2.68), planner_range(4.5, default=2.68), planner_range(0.0, default=2.68)
(0.245, 0.5, 0.1)
"""

from __future__ import annotations

from typing import Callable

import ompl.base as ob
import ompl.geometric as og

from motion.budget import CheckBudget
from motion.params import DEFAULT, MotionParams

__all__ = ["GOAL_TREE_PLANNERS", "MIN_GAIN", "RANGE_FRACTION", "RANGE_MAX_RAD", "RANGE_MIN_RAD", "SIMPLIFY_MAX_CHECKS", "SIMPLIFY_PASSES",
           "planner_range", "simplify_path"]

#: The defaults (``MotionParams``): a pass that shortens the path by no more than ``MIN_GAIN``
#: of its length ends the loop; at most ``SIMPLIFY_PASSES`` passes (the first is the single
#: pass planning used before: reduce, collapse, reduce) and ``SIMPLIFY_MAX_CHECKS`` checks.
MIN_GAIN = DEFAULT.simplify_min_gain_fraction
SIMPLIFY_PASSES = DEFAULT.simplify_passes
SIMPLIFY_MAX_CHECKS = DEFAULT.simplify_max_checks
#: The planner's range (its longest extension, rad) is ``RANGE_FRACTION`` of the start-goal
#: distance, at least ``RANGE_MIN_RAD`` and at most ``RANGE_MAX_RAD`` (and OMPL's default,
#: a fifth of the space's extent, 2.68 rad for the Panda): a 0.49 rad move inside a shelf
#: then extends 0.25 rad at a time instead of jumping across the shelf with 2.68 rad steps.
RANGE_FRACTION = DEFAULT.range_fraction
RANGE_MIN_RAD = DEFAULT.range_min_rad
#: Why a cap below OMPL's default: a goal inside a shelf cell (a back-row pregrasp) is left
#: only through the gap between the boards. RRTConnect keeps an extension only when all of it
#: is free, so with 2.25 rad steps (half of a 4.5 rad ready -> pregrasp) nearly every step out
#: of the cell hits a board; with 0.5 rad steps the goal tree creeps to the opening. In free
#: space short steps cost hardly more checks (a motion is checked at the same resolution,
#: one more end state per step). Measured (benchmarks/arm_motion.py --sets deep, 4 back-row items
#: x 3 seeds): with 2.2 rad steps 3 of the 12 ready -> pregrasp moves spent the 4,000-check
#: budget, each with a goal tree of the goal alone (every step out of the cell refused) and a
#: start tree of 95-105 states; with 0.5 rad none did (goal trees of 6-17 states), and front
#: and cross stayed at 1.000 validated.
RANGE_MAX_RAD = DEFAULT.range_max_rad
#: The planners the cap applies to: those growing a tree from the goal as well as from the
#: start (OMPL's bidirectional ones). A single-tree planner (RRT, KPIECE1, RRT*) reaches a
#: goal only by steps from the start, one per iteration, so short steps multiply its
#: iterations instead of freeing a goal tree: RRT on the front set fell from 0.815 to 0.593
#: validated with the cap (0.778 without it), while BKPIECE1 on the deep set rose from 0.667
#: to 1.000 with it.
GOAL_TREE_PLANNERS = frozenset({"RRTConnect", "BKPIECE1", "LBKPIECE1", "BiTRRT", "BiEST"})


def planner_range(distance: float, *, default: float, fraction: float = RANGE_FRACTION,
                  minimum: float = RANGE_MIN_RAD, maximum: float | None = None) -> float:
    """The planner range of a query whose start and goal are ``distance`` rad apart
    (``maximum``: ``RANGE_MAX_RAD``)."""
    maximum = RANGE_MAX_RAD if maximum is None else maximum
    return round(min(float(default), float(maximum), max(float(minimum), float(fraction) * float(distance))), 12)


def set_planner_range(planner, info: ob.SpaceInformation, distance: float, fraction: float | None, *,
                      params: MotionParams = DEFAULT) -> None:
    """Give ``planner`` the range of a query ``distance`` rad long, at least
    ``params.range_min_rad`` and capped at ``params.range_max_rad`` for ``GOAL_TREE_PLANNERS``
    (planners without a range, e.g. PRM, and ``fraction=None`` keep OMPL's default)."""
    if fraction is None or not hasattr(planner, "setRange"):
        return
    default = 0.2 * info.getMaximumExtent()  # OMPL's configurePlannerRange
    maximum = params.range_max_rad if planner.getName() in GOAL_TREE_PLANNERS else default
    planner.setRange(planner_range(distance, default=default, fraction=fraction, minimum=params.range_min_rad,
                                   maximum=maximum))


def simplify_path(info: ob.SpaceInformation, path: og.PathGeometric, budget: CheckBudget, *,
                  passes: int = SIMPLIFY_PASSES, min_gain: float = MIN_GAIN,
                  on_pass: Callable[[int, og.PathGeometric], None] | None = None) -> int:
    """Shorten ``path`` in place, pass after pass, until a pass gains at most ``min_gain``
    of the length, ``passes`` passes ran or ``budget`` is spent; the number of passes run.

    The validity checks must go through ``budget`` (it refuses those past its count).
    ``on_pass(k, path)`` sees the path after each pass (the caller keeps the first one).
    """
    simplifier = og.PathSimplifier(info)
    simplifier.reduceVertices(path)
    simplifier.collapseCloseVertices(path)
    simplifier.reduceVertices(path)
    done, length = 1, path.length()
    if on_pass is not None:
        on_pass(done, path)
    while done < passes and not budget.spent():
        simplifier.partialShortcutPath(path)
        simplifier.reduceVertices(path)
        simplifier.collapseCloseVertices(path)
        done += 1
        shorter = path.length()
        if on_pass is not None:
            on_pass(done, path)
        if length - shorter <= min_gain * length:
            break
        length = shorter
    return done
