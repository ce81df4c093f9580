"""Seeded fault injection: grasp slip, pose-estimate noise, base slip, an extra obstacle.

The world applies the faults (``sim.world`` / ``sim.execution``), perception reads the
pose noise. One ``numpy.random.Generator`` from ``seed`` drives every draw, so a faulty
run is reproduced from its seed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


SLIP_PHASES = ("lift", "transport")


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
    """

    grasp_slip_probability: float = 0.0
    grasp_slip_phase: str = "lift"
    slip_lift_m: float = 0.01
    pose_noise_m: float = 0.0
    pose_noise_rad: float = 0.0
    base_slip_max_m: float = 0.0
    extra_obstacle: dict[str, Any] | None = None
    seed: int = 0

    def __post_init__(self):
        if not 0.0 <= self.grasp_slip_probability <= 1.0:
            raise ValueError(f"grasp_slip_probability: expected a probability in [0, 1], got {self.grasp_slip_probability}")
        if self.grasp_slip_phase not in SLIP_PHASES:
            raise ValueError(f"grasp_slip_phase: expected one of {', '.join(SLIP_PHASES)}, got {self.grasp_slip_phase!r}")
        for name in ("slip_lift_m", "pose_noise_m", "pose_noise_rad", "base_slip_max_m"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name}: expected a non-negative number, got {getattr(self, name)}")
        if self.extra_obstacle is not None:
            missing = {"size", "pose"} - set(self.extra_obstacle)
            if missing:
                raise ValueError(f"extra_obstacle: expected keys size and pose (and at_action), missing {sorted(missing)}")


@dataclass
class FaultInjector:
    """The live state of the faults in one world: the generator and what has fired."""

    config: FaultConfig = field(default_factory=FaultConfig)
    rng: np.random.Generator = None
    obstacle_spawned: bool = False

    def __post_init__(self):
        if self.rng is None:
            self.rng = np.random.default_rng(self.config.seed)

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
