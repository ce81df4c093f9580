"""Every tunable of the TMI in one place, with its unit in its name (CONVENTIONS 14).

``TmiParams`` is frozen; ``TmiParams.from_mapping`` / ``from_yaml`` override the
documented defaults (per scene or robot: ``Engine(..., tmi_params=...)``), and an unknown
name or a value of the wrong kind raises ``TmiParamsError`` (an ``OptionError`` and a
``DomainError``) naming it; budgets and counts must be at least 1.

Limits count work, not seconds (CONVENTIONS 15): a motion query stops after
``max_checks_per_query`` validity checks and an action after ``max_checks_per_action``,
so a seeded run is the same on an idle and on a busy machine; the wall-clock
``safety_time_s_per_action`` only guards against a runaway action.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Mapping


from core.errors import DomainError, OptionError, TmiParamsError, shown
from core.params import read_overrides, with_overrides
from motion import DEFAULT_BASE_MAX_CHECKS, DEFAULT_MAX_CHECKS

__all__ = ["TmiParams", "TmiParamsError"]


#: budgets and counts that must be at least 1 (0 would fail every action at once);
#: ``grasp_look_frames`` may be 0: no close look before a grasp
POSITIVE_INTEGERS = ("max_yaw_tries", "max_checks_per_query", "min_checks_per_query", "base_max_checks_per_query",
                     "max_checks_per_action", "look_frames", "find_viewpoints", "release_slots",
                     "local_approach_attempts", "staging_steps", "release_free_steps")
#: limits and steps that must be above 0
POSITIVE_NUMBERS = ("safety_time_s_per_action", "yaw_step_deg", "staging_step_m", "release_tolerance_m",
                    "blame_step_rad", "release_free_step_m")


@dataclass(frozen=True)
class TmiParams:
    """The TMI's tunables. Defaults are the values the benchmarks were measured with."""

    # --- yaw variation (paper III.B.4 (D)): 0, +8, -8, ... degrees, at most 11 tries
    yaw_step_deg: float = 8.0
    max_yaw_tries: int = 11
    # --- work budgets (validity checks of the collision checker)
    max_checks_per_query: int = DEFAULT_MAX_CHECKS  # one OMPL arm query (4000: at least the paper's 0.5 s)
    min_checks_per_query: int = 300         # a query never starts with less than this left
    base_max_checks_per_query: int = DEFAULT_BASE_MAX_CHECKS  # one SE2 base query (disc checks are cheap)
    max_checks_per_action: int = 150000     # all queries of one action together
    safety_time_s_per_action: float = 900.0  # a safety net far above normal use, never the limit
    # --- perception
    look_frames: int = 3                   # camera frames fused per look
    grasp_look_frames: int = 8             # frames fused by the close look right before a grasp
    find_viewpoints: int = 3               # viewpoints FindObj tries per action
    max_hider_removals: int = 3            # items moved aside to look behind, per item not found
    look_above_level_m: float = 0.08       # an empty guess looks this far above a shelf level
    unknown_relooks: int = 1               # closer looks at what the detector could not name, per look
    # --- grasping
    fingers_closed_m: float = 0.0025       # an opening below this holds nothing
    grasp_slack_m: float = 0.03            # fingers stopped this much wider than the item still hold it
    grasp_width_noise_m: float = 0.003     # a perceived width may be this much short of the truth
    #: free play (both sides together) between the open fingers and the item's perceived width
    #: plus its noise under which a grasp is tried only after every roomier one failed
    min_grasp_clearance_m: float = 0.008
    #: a failed motion's blame: the straight joint line between its ends is checked every
    #: this many radians (the largest joint step) for what stands in the way
    blame_step_rad: float = 0.05
    pick_pitches_deg: tuple[float, ...] = (0.0, 30.0, 40.0)  # level hand first, then tilted down
    tall_item_m: float = 0.18              # items this tall are also tried grasped higher up
    #: a tilted hand whose palm would push on the item's near face goes in less deep until it
    #: does not, keeping at least this fraction of the item's depth between the fingers
    tilted_min_enclosed_fraction: float = 0.25
    tall_raise_fraction: float = 0.2       # ... this fraction of their height above the centre
    lift_m: float = 0.03                   # the lift off the support after closing
    pregrasp_outside_m: float = 0.03       # fingertips this far outside the furniture's front
    pregrasp_min_m: float = 0.10
    pregrasp_max_m: float = 0.30
    pregrasp_max_tilted_m: float = 0.20    # a tilted hand enters from nearer (the board above)
    tilted_entry_raise_m: float = 0.02     # a tilted hand enters level, this far above the grasp
    #: (lateral, back) shifts of the base pose for an item after failed picks of it
    base_variations_m: tuple[tuple[float, float], ...] = (
        (0.0, 0.0), (0.07, 0.0), (-0.07, 0.0), (0.0, 0.06), (0.12, 0.03), (-0.12, 0.03))
    # --- carrying and releasing
    held_margin_m: float = 0.02            # clearance around a carried object in free space
    # a picked item's believed cuboid inside a wall or board by at most this (perception noise)
    # is carried as if moved out of it (``motion.arm.settle``): else its model starts the way out colliding
    held_settle_m: float = 0.02
    release_drop_m: float = 0.01           # the item is let go this far above its surface
    release_above_m: float = 0.05          # the prerelease is this far above the release
    retreat_m: float = 0.10                # the open hand backs (over a basket: rises) this far
    prerelease_min_m: float = 0.10
    prerelease_max_m: float = 0.30
    release_slots: int = 6                 # empty slots (drop points) tried per release
    #: a released item perceived farther than this (horizontally) from where it was set
    #: was moved (by the hand, or it sat elsewhere in the hand than believed): RELEASE_FAILED
    #: (three fused frames of 1 cm pose noise stay well inside it; a drag of centimetres not)
    release_tolerance_m: float = 0.03
    #: after opening on an open top, the fingers rise until their lowest point is this far
    #: above the item's top before the hand backs out (rising, they slide along its sides;
    #: backing out level at once, they dragged a short can 1.3 cm toward a counter's edge)
    release_clear_m: float = 0.02
    #: a released item still pressed on the open hand (at least this force): the hand backs
    #: off along the contacts' normals, first in a step of this length (halved when the push
    #: comes from the other side), at most this many steps, before it retreats
    release_free_force_n: float = 0.5
    release_free_step_m: float = 0.005
    release_free_steps: int = 6
    #: the way out after a release stops on a touch of the released item, backs off it and
    #: is planned again at most this many times (then it may touch it)
    release_retreat_stops: int = 2
    #: the open hand as a slot is checked against its neighbours (the Panda hand): half
    #: thickness of a finger, and the hand body behind the palm (half width across the
    #: fingers, length along the approach, half thickness)
    finger_half_width_m: float = 0.01
    hand_half_width_m: float = 0.105
    hand_length_m: float = 0.065
    hand_half_thickness_m: float = 0.035
    release_reach_margin_m: float = 0.10   # slots this far inside the arm's reach come first
    #: where the hand carries an object the folded arm cannot take: (x, y, z) in the base frame
    carry_points_m: tuple[tuple[float, float, float], ...] = (
        (0.40, 0.0, 1.10), (0.45, 0.0, 1.0), (0.35, 0.0, 1.20), (0.45, 0.0, 1.20), (0.50, 0.0, 1.10))
    #: (distance, rise) of the straight back-outs of an empty hand, tried in order
    back_out_m: tuple[tuple[float, float], ...] = ((0.15, 0.01), (0.10, 0.0), (0.06, 0.0))
    ready_tolerance_rad: float = 0.01      # the arm counts as folded within this of ready
    # --- base
    local_approach_attempts: int = 2       # the straight approach again after a short stop
    base_goal_tolerance_m: float = 0.01
    base_goal_tolerance_rad: float = 0.02
    staging_step_m: float = 0.05           # the global goal backs off in these steps ...
    staging_steps: int = 20                # ... at most this many
    floor_margin_m: float = 3.0            # the base planner's floor around the furniture
    carry_sweep_margin_m: float = 0.05     # kept around an item the arm holds out while the base moves

    def __post_init__(self):
        """Raises ``TmiParamsError`` naming the field and what it expects."""
        for f in fields(self):
            value = getattr(self, f.name)
            numbers = _flatten(value)
            if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in numbers):
                raise TmiParamsError(f"TmiParams.{f.name}: expected finite numbers, got {shown(value)}")
            if any(v < 0 for v in numbers) and not f.name.startswith(("base_variations", "carry_points")):
                raise TmiParamsError(f"TmiParams.{f.name}: expected non-negative values, got {shown(value)}")
            if isinstance(f.default, int) and not isinstance(value, int):
                raise TmiParamsError(f"TmiParams.{f.name}: expected an integer, got {shown(value)}")
        for name in POSITIVE_INTEGERS:
            if getattr(self, name) < 1:
                raise TmiParamsError(f"TmiParams.{name}: expected an integer >= 1, got {shown(getattr(self, name))}")
        for name in POSITIVE_NUMBERS:
            if getattr(self, name) <= 0:
                raise TmiParamsError(f"TmiParams.{name}: expected a number > 0, got {shown(getattr(self, name))}")
        if self.min_checks_per_query > self.max_checks_per_query:
            raise TmiParamsError(f"TmiParams.min_checks_per_query: expected at most max_checks_per_query "
                                 f"({self.max_checks_per_query}), got {self.min_checks_per_query}")

    @property
    def yaw_step_rad(self) -> float:
        return math.radians(self.yaw_step_deg)

    @property
    def pick_pitches_rad(self) -> tuple[float, ...]:
        return tuple(math.radians(v) for v in self.pick_pitches_deg)

    @classmethod
    def from_mapping(cls, overrides: Mapping[str, Any] | None, *, source: str = "tmi params") -> "TmiParams":
        """The defaults with ``overrides`` applied; an unknown name raises ``TmiParamsError``."""
        return with_overrides(cls, overrides, source=source, what="TMI parameters", error=TmiParamsError)

    @classmethod
    def from_yaml(cls, path: str | Path) -> "TmiParams":
        """Overrides read from a YAML mapping file."""
        return read_overrides(path, what="TMI parameters", error=TmiParamsError,
                              build=lambda data, source: cls.from_mapping(data, source=source))


def _flatten(value) -> list:
    if isinstance(value, (tuple, list)):
        return [v for item in value for v in _flatten(item)]
    return [value]
