"""The mobile robot's battery: capacity, drain per metre driven, per second of arm motion and
per second idle, charging at the dock (seed 001: autonomous recharging).

The scene file declares it under ``robot.battery`` (``domains/scenes/README.md``); every value
is in watt-hours (Wh) or Wh per unit, named with its unit. ``sim.scene.power.battery_problems`` checks a scene's
block beyond its field types (a negative drain, a threshold above the capacity) and
``sim.scene`` raises them as one ``BatteryConfigError`` naming the file and field.

The simulator drains it from its own execution path (``sim.world``): base travel as the base
moves, arm seconds as arm paths run, idle seconds as physics steps; a dock's charging contacts
touching the robot charge it while the world steps. The level never goes below zero: a robot
that reaches zero has run flat (``ran_flat``), and every later motion is refused.
"""

from __future__ import annotations

from dataclasses import dataclass

from sim.scene.power import BatterySpec


@dataclass
class Battery:
    """The battery's state while the world runs; every drain is clamped at an empty battery."""

    spec: BatterySpec
    level_wh: float = 0.0
    ran_flat: bool = False
    travelled_m: float = 0.0
    arm_s: float = 0.0
    charged_wh: float = 0.0

    @staticmethod
    def from_spec(spec: BatterySpec) -> "Battery":
        level = spec.capacity_wh if spec.level_wh is None else spec.level_wh
        return Battery(spec, float(level))

    @property
    def capacity_wh(self) -> float:
        return float(self.spec.capacity_wh)

    @property
    def fraction(self) -> float:
        return self.level_wh / self.capacity_wh

    def _drain(self, wh: float) -> None:
        self.level_wh -= wh
        if self.level_wh <= 0.0:
            self.level_wh = 0.0
            self.ran_flat = True

    def drive(self, metres: float) -> None:
        self.travelled_m += metres
        self._drain(metres * self.spec.drain_wh_per_m)

    def arm(self, seconds: float) -> None:
        self.arm_s += seconds
        self._drain(seconds * self.spec.drain_wh_per_arm_s)

    def idle(self, seconds: float) -> None:
        self._drain(seconds * self.spec.idle_wh_per_s)

    def charge(self, seconds: float) -> None:
        """Charge for ``seconds`` (idle drain included), up to the capacity."""
        gained = min(seconds * (self.spec.charge_wh_per_s - self.spec.idle_wh_per_s),
                     self.capacity_wh - self.level_wh)
        self.level_wh += max(gained, 0.0)
        self.charged_wh += max(gained, 0.0)
