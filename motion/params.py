"""Every tunable of the motion planner in one place, with its unit in its name (CONVENTIONS 14).

``MotionParams`` is frozen; ``MotionParams.from_mapping`` / ``from_yaml`` override the
documented defaults, and an unknown name, a value of the wrong kind or one out of range
raises ``OptionError`` naming it. ``ArmMotionPlanner``, ``ArmPlanning``, ``BasePlanner``,
``InverseKinematics``, ``SphereChecker`` and ``certify_edge``/``certify_path`` take one as
``params=``; a keyword option of theirs left at None (``range_fraction``, where None means
OMPL's default: left out, ``FROM_PARAMS``) takes its value from it. ``DEFAULT`` holds the
defaults, which the module-level names other packages import (``DEFAULT_MAX_CHECKS``,
``NEAR_RAD``, ...) are defined from.

Limits count work, not seconds (CONVENTIONS 15): a query stops after
``max_checks_per_query`` validity checks; ``safety_time_s_per_query`` only guards against a
hung query.

Left out on purpose, as module constants where they are used: the sphere fitting of
``motion.spheres.build`` (``MARGIN_M``, ``MAX_EDGE_M``, ``BULGES_M``, ...: they made the
stored ``motion/spheres/data/*.json``, so changing one means rebuilding the data) and the
distance tables of ``motion.spheres.pair_tables`` (``CAP_M``, ``STEPS``: cached per process
by robot and link pair, and on disk by ``table_store`` with these values in the file's name); ``HULL_BELOW_M`` and ``HULL_PAD_M`` of
``motion.spheres.bounds``, read inside numba kernels as compile-time constants; the
sentinels ``NEVER`` (kernel, checker) and ``HELD`` (certify); the name tuples and registries
(``PLANNERS``, ``CANDIDATE_PLANNERS``, ``GOAL_TREE_PLANNERS``, ``BATCH_PLANNERS``,
``COLLISION_MODELS``, ``DEFAULT_COLLISION_MODEL``, the kernel's ``SLOTS_F``/``SLOTS_I``/``SCRATCH``);
and paths (``DATA_DIR``, ``CACHE_DIRECTORY``).

>>> MotionParams().max_checks_per_query
4000
>>> MotionParams.from_mapping({"path_margin_m": 0.01}).path_margin_m
0.01
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Mapping


from core.errors import OptionError, shown
from core.params import read_overrides, with_overrides

__all__ = ["DEFAULT", "FROM_PARAMS", "MotionParams"]

#: budgets and counts that must be at least 1
POSITIVE_INTEGERS = ("max_checks_per_query", "base_max_checks_per_query", "base_simplify_max_checks",
                     "simplify_passes", "simplify_max_checks", "certify_max_steps", "sphere_layouts_kept",
                     "held_cells_per_extent")
#: limits, steps and fractions that must be above 0
POSITIVE_NUMBERS = ("safety_time_s_per_query", "range_fraction", "range_min_rad", "range_max_rad", "ik_near_rad",
                    "margin_check_fraction", "certify_eps_m", "certify_cap_m", "certify_lookahead_fraction")
#: may be None (``tmi_range_fraction``: None keeps OMPL's default planner range)
OPTIONAL = ("tmi_range_fraction",)


@dataclass(frozen=True)
class MotionParams:
    """The motion planner's tunables. Defaults are the values the benchmarks were measured with."""

    # --- work budgets (validity checks of the collision checker; ``motion.budget``)
    #: one arm query: start, goal, direct segment, planner, certification (the shortcut after
    #: a solution is bounded separately). Measured with benchmarks/arm_motion.py (grocery.yaml,
    #: 9 display_1 front items x 20 seeds, ready -> pregrasp -> grasp; success RRTConnect /
    #: BKPIECE1): a 0.5 s limit 0.978 / 0.617 (on a shared, loaded machine); 2000 checks
    #: 0.994 / 0.761; 4000 checks 1.000 / 0.983; 8000 checks 1.000 / 1.000. The median query
    #: spends 210 / 1100 checks, p95 1287 / ~5000 (two segments). 4000 keeps both planners at
    #: or above their 0.5 s success with 2x headroom for RRTConnect; a failing query costs
    #: ~4000 x 0.35 ms ~ 1.5 s.
    max_checks_per_query: int = 4000
    #: wall-clock safety net of one query: never reached in normal use (a full check budget
    #: takes ~1 s), it only stops a query that hangs on a stalled or overloaded machine
    safety_time_s_per_query: float = 30.0
    #: one global base query (``motion.base``): planning used 194-619 checks on grocery.yaml
    #: (every ordered pair of the start and the three furniture fronts, seeds 0-2)
    base_max_checks_per_query: int = 20000
    #: the simplification of a found base path (OMPL's ``simplifyMax`` used 1800-6600 on the
    #: same queries, so it finishes within this and paths match the unbounded ones)
    base_simplify_max_checks: int = 10000
    # --- arm path shortening and planner range (``motion.arm.simplify``)
    simplify_min_gain_fraction: float = 0.01  # a pass gaining no more than this of the length ends the loop
    simplify_passes: int = 8               # passes at most (the first: reduce, collapse, reduce)
    simplify_max_checks: int = 2000        # the simplification of one found path (a budget of its own)
    #: the planner's range (longest extension) is this fraction of the start-goal distance,
    #: at least ``range_min_rad`` and, for the planners growing a tree from the goal, at
    #: most ``range_max_rad``: a goal inside a shelf cell is left only through the gap
    #: between the boards, and with long steps nearly every step out of the cell hits a board
    range_fraction: float = 0.5
    range_min_rad: float = 0.1
    range_max_rad: float = 0.5
    #: times a refused stretch of a found path is replanned alone before the query restarts
    #: (``ArmMotionPlanner._repaired``); each round's discrete checks are 4x finer
    repair_rounds: int = 3
    # --- inverse kinematics (``motion.arm.ik``)
    ik_near_rad: float = math.pi / 2       # a solution this near the reference on every joint is on its branch
    ik_restarts: int = 0                   # seeds perturbed around the reference (a hand line steps from its last)
    ik_restart_rad: float = 0.15           # ... by up to this much
    ik_spare_seeds: int = 3                # seeds tried after the first valid but far solution
    # --- the TMI-facing ``ArmPlanning`` (``motion.arm.planning``)
    #: IK restarts and spare seeds of a goal query: none (with 4 restarts a tabletop pick
    #: chose another grasp configuration and the box slipped; with spare seeds a release
    #: dropped the box beside the basket); ``ik_approach`` is the way to a near pair
    tmi_ik_restarts: int = 0
    tmi_ik_spare_seeds: int = 0
    #: None: the TMI keeps OMPL's default planner range (with the range from the query an
    #: occluded-target order of tests/e2e/test_scenarios.py released coffee_can_1 21 cm
    #: from its slot, on another carry path)
    tmi_range_fraction: float | None = None
    #: clearance a free-space path keeps from obstacles where its start and goal allow: the
    #: arm lags a path under position control by up to ~0.04 rad, and a path certified with
    #: nothing to spare was touched in execution (7 % of 30 seeded plans with 0 mm, none with 5 mm)
    path_margin_m: float = 0.005
    #: the share of a query's checks planning with the margin may spend before the query is
    #: planned again without it (a back-row pick between two boards finds no such path)
    margin_check_fraction: float = 1.0
    min_path_margin_m: float = 0.0005      # a relaxed margin below this gets no checker of its own
    # --- certification by conservative advancement (``motion.certify``)
    certify_eps_m: float = 1e-4            # clearance beyond the margin below which an edge is refused
    #: distances are measured up to this beyond the margin: larger allows longer steps in free
    #: space, at the cost of more narrow-phase queries per check
    certify_cap_m: float = 0.1
    certify_max_steps: int = 3000          # advancement steps (checks) per edge before it is refused
    certify_lookahead_fraction: float = 0.7  # the next probe beyond the covered stretch, of the last half-width
    certify_bound_slack_m: float = 0.004   # a sphere bound (up to ~3 cm short) leaving less slack: ask PyBullet
    # --- the sphere model (``motion.spheres``)
    sphere_bound_pad_m: float = 0.001      # off every sphere bound: PyBullet's shape margins (spheres hold 2 mm more)
    sphere_coarse_m: float = 0.25          # a group whose bounding sphere is this far needs no finer bound
    sphere_layouts_kept: int = 32          # layouts (obstacles near the arm, held object) a ``SphereBounds`` keeps
    sphere_hull_pad_m: float = 0.004       # hull tests: beyond PyBullet's margins (1 mm per convex shape)
    held_cells_per_extent: int = 3         # the held object's box is cut into cells of 1/3 of its largest extent

    def __post_init__(self):
        """Raises ``OptionError`` naming the field and what it expects."""
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None and f.name in OPTIONAL:
                continue
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
                raise OptionError(f"MotionParams.{f.name}: expected a finite number, got {shown(value)}")
            if isinstance(f.default, int) and not isinstance(value, int):
                raise OptionError(f"MotionParams.{f.name}: expected an integer, got {shown(value)}")
            if value < 0:
                raise OptionError(f"MotionParams.{f.name}: expected a value >= 0, got {shown(value)}")
        for name in POSITIVE_INTEGERS:
            if getattr(self, name) < 1:
                raise OptionError(f"MotionParams.{name}: expected an integer >= 1, got {shown(getattr(self, name))}")
        for name in POSITIVE_NUMBERS + OPTIONAL:
            value = getattr(self, name)
            if value is not None and value <= 0:
                raise OptionError(f"MotionParams.{name}: expected a number > 0, got {shown(value)}")
        if self.range_min_rad > self.range_max_rad:
            raise OptionError(f"MotionParams.range_min_rad: expected at most range_max_rad "
                              f"({self.range_max_rad}), got {self.range_min_rad}")
        for name in ("margin_check_fraction", "certify_lookahead_fraction", "simplify_min_gain_fraction"):
            if getattr(self, name) > 1:
                raise OptionError(f"MotionParams.{name}: expected a fraction <= 1, got {shown(getattr(self, name))}")

    @classmethod
    def from_mapping(cls, overrides: Mapping[str, Any] | None, *, source: str = "motion params") -> "MotionParams":
        """The defaults with ``overrides`` applied; an unknown name raises ``OptionError`` listing the known ones."""
        return with_overrides(cls, overrides, source=source, what="motion parameters", error=OptionError,
                              optional=OPTIONAL)

    @classmethod
    def from_yaml(cls, path: str | Path) -> "MotionParams":
        """Overrides read from a YAML mapping file."""
        return read_overrides(path, what="motion parameters", error=OptionError,
                              build=lambda data, source: cls.from_mapping(data, source=source))


class _FromParams:
    """The default of a keyword option whose None means something else (``range_fraction``)."""

    def __repr__(self) -> str:
        return "FROM_PARAMS"


#: an option left at this takes its value from the ``MotionParams`` given alongside
FROM_PARAMS = _FromParams()

#: the defaults, which module-level names (``DEFAULT_MAX_CHECKS``, ``NEAR_RAD``, ...) are defined from
DEFAULT = MotionParams()
