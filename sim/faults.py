"""Seeded fault injection: grasp slip, pose-estimate noise, base slip, an extra obstacle,
a safety stop on contact at a chosen phase.

The world applies the faults (``sim.world`` / ``sim.execution``), perception reads the
pose noise. One ``numpy.random.Generator`` from ``seed`` drives every draw, so a faulty
run is reproduced from its seed; the contact stop draws nothing (it fires where it is
configured), so adding one leaves the other faults' draws as they were.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from core.errors import FaultConfigError, shown

SLIP_PHASES = ("lift", "transport")
#: the keys of one ``contact_stop`` entry, with their defaults (None: required)
CONTACT_STOP_KEYS = {"phase": None, "contact": None, "after_waypoints": 1, "times": 1}


@dataclass(frozen=True)
class FaultConfig:
    """What goes wrong, and how often.

    grasp_slip_probability: chance that a grasp fails (the paper's failed grasp, Figure
        17b). With ``grasp_slip_phase="lift"`` (the default) it is drawn once per grasp,
        when the gripper closes on an object; if it fires, the object slips out during
        the first carrying arm motion after the grasp (the lift off its support), as soon
        as it has risen ``slip_lift_m`` above where it was grasped (or at the end of the
        motion's first segment), so it drops back onto the furniture it came from, where
        perception sees it again and it can be picked once more.
    grasp_slip_phase: ``"lift"`` (default, above) or ``"transport"``: drawn once per arm
        motion that carries an object, the object falls midway through the motion (it may
        land anywhere, e.g. on the floor).
    slip_lift_m: how far the object rises before a lift-phase slip drops it.
    pose_noise_m / pose_noise_rad: sigma of the Gaussian noise perception adds to
        detected positions and yaws (used when ``Perception`` is given no noise).
    base_slip_max_m: the base stops short of its goal by U(0, base_slip_max_m) metres,
        as on the carpet in the paper's demonstration.
    extra_obstacle: ``{"at_action": 3, "size": [sx, sy, sz], "pose": {x, y, z, yaw}}``;
        a box appears before the world's ``at_action``-th execution call (0-based), or
        when ``world.trigger_extra_obstacle()`` is called.
    contact_stop: ``{"phase": "postgrasp", "contact": "<body id>", "after_waypoints": 3,
        "times": 1}``, or a list of such entries: an execution call whose ``phase``
        keyword equals ``phase`` (an arm motion such as ``"postgrasp"``, ``"escape"``, or
        a base motion, ``"global_navigation"`` / ``"local_approach"``) stops after
        ``after_waypoints`` interpolated waypoints (default 1; at its last waypoint if it
        has fewer) as a safety stop on contact with ``contact`` does: status COLLISION,
        ``contacts == (contact,)``, an arm's ``details["retrace"]``. Each entry fires on
        the first ``times`` (default 1) matching calls; ``details["injected"]`` tells an
        injected stop from a real one. ``contact`` must name a body of the world.
    """

    grasp_slip_probability: float = 0.0
    grasp_slip_phase: str = "lift"
    slip_lift_m: float = 0.01
    pose_noise_m: float = 0.0
    pose_noise_rad: float = 0.0
    base_slip_max_m: float = 0.0
    extra_obstacle: dict[str, Any] | None = None
    contact_stop: dict[str, Any] | list[dict[str, Any]] | None = None
    seed: int = 0

    def __post_init__(self):
        """Raises ``FaultConfigError`` (a ``ValueError``) naming the field that is wrong."""
        probability = self.grasp_slip_probability
        if not _is_number(probability) or not 0.0 <= probability <= 1.0:
            raise FaultConfigError(f"grasp_slip_probability: expected a probability in [0, 1], got {shown(probability)}")
        if not isinstance(self.grasp_slip_phase, str) or self.grasp_slip_phase not in SLIP_PHASES:
            raise FaultConfigError(f"grasp_slip_phase: expected one of {', '.join(SLIP_PHASES)}, "
                                   f"got {shown(self.grasp_slip_phase)}")
        for name in ("slip_lift_m", "pose_noise_m", "pose_noise_rad", "base_slip_max_m"):
            if not _is_number(getattr(self, name)) or getattr(self, name) < 0:
                raise FaultConfigError(f"{name}: expected a finite non-negative number, got {shown(getattr(self, name))}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or not 0 <= self.seed < 2**32:
            raise FaultConfigError(f"seed: expected an integer in 0..2**32-1, got {shown(self.seed)}")
        if self.extra_obstacle is not None:
            if not isinstance(self.extra_obstacle, dict):
                raise FaultConfigError(f"extra_obstacle: expected a dict with keys size, pose (and at_action), "
                                       f"got {shown(self.extra_obstacle)}")
            missing = {"size", "pose"} - set(self.extra_obstacle)
            if missing:
                raise FaultConfigError(f"extra_obstacle: expected keys size and pose (and at_action), "
                                       f"missing {sorted(missing)}")
            at = self.extra_obstacle.get("at_action")
            if at is not None and (isinstance(at, bool) or not isinstance(at, (int, np.integer)) or at < 0):
                raise FaultConfigError(f"extra_obstacle.at_action: expected a non-negative integer, got {shown(at)}")
        self.contact_stops  # noqa: B018 - validates the entries

    @property
    def contact_stops(self) -> tuple[dict[str, Any], ...]:
        """The ``contact_stop`` entries, each with every key (defaults filled in), validated."""
        spec = self.contact_stop
        if spec is None:
            return ()
        entries = [spec] if isinstance(spec, dict) else spec
        if not isinstance(entries, (list, tuple)) or not entries:
            raise FaultConfigError(f"contact_stop: expected a dict or a non-empty list of dicts with keys "
                                   f"{', '.join(CONTACT_STOP_KEYS)}, got {spec!r}")
        return tuple(_contact_stop(entry, "contact_stop" if isinstance(spec, dict) else f"contact_stop[{index}]")
                     for index, entry in enumerate(entries))


def _is_number(value) -> bool:
    """A finite real number (not a bool, not a string such as "often")."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool) \
        and bool(np.isfinite(value))


def _contact_stop(entry, where: str) -> dict[str, Any]:
    """One validated ``contact_stop`` entry with its defaults; ``where`` names it in errors."""
    if not isinstance(entry, dict):
        raise FaultConfigError(f"{where}: expected a dict with keys {', '.join(CONTACT_STOP_KEYS)}, got {entry!r}")
    unknown = sorted(set(entry) - set(CONTACT_STOP_KEYS))
    if unknown:
        raise FaultConfigError(f"{where}: unknown keys {unknown}; known: {', '.join(CONTACT_STOP_KEYS)}")
    result = {key: entry.get(key, default) for key, default in CONTACT_STOP_KEYS.items()}
    for key in ("phase", "contact"):
        if not isinstance(result[key], str) or not result[key]:
            raise FaultConfigError(f"{where}.{key}: expected a non-empty string, got {result[key]!r}")
    for key in ("after_waypoints", "times"):
        value = result[key]
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise FaultConfigError(f"{where}.{key}: expected a positive integer, got {value!r}")
        result[key] = int(value)
    return result


@dataclass
class FaultInjector:
    """The live state of the faults in one world: the generator and what has fired."""

    config: FaultConfig = field(default_factory=FaultConfig)
    rng: np.random.Generator = None
    obstacle_spawned: bool = False
    contact_stops_fired: list[int] = None   # per ``contact_stop`` entry: how often it fired

    def __post_init__(self):
        if self.rng is None:
            self.rng = np.random.default_rng(self.config.seed)
        if self.contact_stops_fired is None:
            self.contact_stops_fired = [0] * len(self.config.contact_stops)

    def contact_stop(self, phase: str) -> dict[str, Any] | None:
        """The ``contact_stop`` entry an execution call of ``phase`` fires (counted as
        fired), if any: the first for that phase that has not fired ``times`` yet."""
        if not phase:
            return None
        for index, entry in enumerate(self.config.contact_stops):
            if entry["phase"] == phase and self.contact_stops_fired[index] < entry["times"]:
                self.contact_stops_fired[index] += 1
                return entry
        return None

    def grasp_slips(self) -> bool:
        """One draw of the slip probability (per grasp or per carrying motion)."""
        p = self.config.grasp_slip_probability
        return p > 0.0 and bool(self.rng.random() < p)

    def slip_on_grasp(self) -> bool:
        """Drawn when the gripper closes on an object: does this grasp fail during the lift?"""
        return self.config.grasp_slip_phase == "lift" and self.grasp_slips()

    def slip_in_transport(self) -> bool:
        """Drawn per carrying arm motion in the ``transport`` phase."""
        return self.config.grasp_slip_phase == "transport" and self.grasp_slips()

    def base_shortfall(self) -> float:
        high = self.config.base_slip_max_m
        return float(self.rng.uniform(0.0, high)) if high > 0 else 0.0

    def obstacle_due(self, action_index: int) -> bool:
        spec = self.config.extra_obstacle
        return (spec is not None and not self.obstacle_spawned
                and spec.get("at_action") is not None and action_index >= int(spec["at_action"]))
