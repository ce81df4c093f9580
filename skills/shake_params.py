"""``ShakeParams``: the bag-shaking task's geometry and motion, with units in the names.

Table I of the seed: the gripper's 19 states on a 3-D grid, the centre and 1-3 steps
either way along X, Y and Z (``STATES``); an action is a target state and a speed, so
amplitude (how many steps) and speed are the choices. Frozen, YAML-overridable, checked.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Mapping

from core.errors import SkillError, shown
from core.params import value_like


def _table_one() -> tuple[tuple[str, int], ...]:
    """(axis, signed steps) of each state: 0 centre, then X3- .. X3+, Y3- .. Y3+, Z3- .. Z3+."""
    states = [("C", 0)]
    for axis in "XYZ":
        states += [(axis, k) for k in (-3, -2, -1, 1, 2, 3)]
    return tuple(states)


STATES = _table_one()
STATE_NAMES = tuple("center" if axis == "C" else f"{axis}{abs(k)}{'+' if k > 0 else '-'}" for axis, k in STATES)
SPEEDS = ("slow", "fast")


@dataclass(frozen=True)
class ShakeParams:
    """The container, the cubes, the grid and the motion (metres, kilograms, seconds)."""

    cubes: int = 5                          # how many cubes the container holds (known in advance)
    cube_size_m: float = 0.025
    cube_mass_kg: float = 0.02
    cube_friction: float = 0.5
    container_inner_m: tuple = (0.10, 0.06, 0.10)   # inner x, y, z (z: the opening axis) of the open box
    container_wall_m: float = 0.005
    container_mass_kg: float = 0.3
    handle_length_m: float = 0.08           # the bar under the container's bottom the hand holds
    handle_width_m: float = 0.02
    centre_m: tuple = (0.42, 0.0, 0.90)     # the container's centre in the centre state (world)
    tilt_deg: float = 95.0                  # the held container's opening: 90 = sideways (+x), more = down
    step_m: float = 0.03                    # one grid step of Table I
    speeds_m_s: tuple = (0.12, 0.5)         # slow, fast
    min_move_s: float = 0.05
    hold_s: float = 0.3                     # a move to the state it is in: the robot holds still
    dwell_s: float = 0.15                   # after each move, before the cubes are counted
    max_moves: int = 8                      # moves of one episode (a count: the limit of an episode)
    settle_s: float = 0.5                   # the cubes come to rest in the container at reset
    jitter_m: float = 0.01                  # seeded displacement of the cubes at reset
    camera_eye_m: tuple = (0.80, -0.60, 1.60)      # the workspace camera that counts the cubes (world)
    camera_target_m: tuple = (0.62, 0.0, 0.72)
    verify_eye_m: tuple = (0.80, 0.60, 1.60)       # the second viewpoint of the verifying look
    camera_fov_deg: float = 60.0
    image_width: int = 160
    image_height: int = 120
    min_pixels: int = 6                     # a cube seen with fewer pixels is not counted
    on_table_m: float = 0.05                # a seen cube within this height over the collection area is out

    def __post_init__(self):
        for name in ("cube_size_m", "cube_mass_kg", "cube_friction", "container_wall_m", "container_mass_kg",
                     "handle_length_m", "handle_width_m", "step_m", "min_move_s", "hold_s", "on_table_m"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or isinstance(value, bool) or not value > 0:
                raise SkillError(f"ShakeParams.{name}: expected a positive number, got {shown(value)}")
        for name in ("cubes", "max_moves", "image_width", "image_height", "min_pixels"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise SkillError(f"ShakeParams.{name}: expected an integer >= 1, got {shown(value)}")
        if len(self.speeds_m_s) != len(SPEEDS) or min(self.speeds_m_s) <= 0:
            raise SkillError(f"ShakeParams.speeds_m_s: expected {len(SPEEDS)} positive speeds, got {shown(self.speeds_m_s)}")
        if len(self.container_inner_m) != 3 or min(self.container_inner_m) <= self.cube_size_m:
            raise SkillError(f"ShakeParams.container_inner_m: expected 3 sizes larger than a cube "
                             f"({self.cube_size_m} m), got {shown(self.container_inner_m)}")
        if len(self.centre_m) != 3:
            raise SkillError(f"ShakeParams.centre_m: expected (x, y, z), got {shown(self.centre_m)}")

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any] | None, *, source: str = "shake params") -> "ShakeParams":
        if not data:
            return cls()
        if not isinstance(data, Mapping):
            raise SkillError(f"{source}: expected a mapping of parameter -> value, got {shown(data)}")
        known = {f.name: f.default for f in fields(cls)}
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise SkillError(f"{source}: unknown shake parameters {unknown}; known: {', '.join(known)}")
        return cls(**{k: value_like(known[k], v, f"{source}: {k}", SkillError) for k, v in data.items()})

    @property
    def n_states(self) -> int:
        return len(STATES)

    @property
    def n_actions(self) -> int:
        return len(STATES) * len(SPEEDS)


def action_of(state: int, speed: str) -> int:
    """The action index of moving to ``state`` at ``speed`` ("slow" or "fast")."""
    return SPEEDS.index(speed) * len(STATES) + state


def describe_action(action: int) -> str:
    speed, state = divmod(int(action), len(STATES))
    return f"{STATE_NAMES[state]}/{SPEEDS[speed]}"


def expert_actions(*, out: str = "X1+", back: str = "center") -> list[int]:
    """A good shaking policy of a human who knows the task (the scripted advisor's): from the
    ``back`` state jerk fast to ``out``, from there fast back (the reversal throws the cubes
    out of the opening); from any other state go fast to ``back``."""
    go_out, go_back = action_of(STATE_NAMES.index(out), "fast"), action_of(STATE_NAMES.index(back), "fast")
    return [go_out if name == back else go_back for name in STATE_NAMES]
