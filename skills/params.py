"""``LearnerParams``: every tunable of the Q(lambda) / CQ(lambda) learners, checked once.

The defaults are the seed's (Kartoun et al., the 11x11 experiments): alpha = 0.95,
gamma = 0.99, lambda = 0.5, N = 2 episodes in L_ave. The options that decide how advice
enters a Watkins learner are explicit (DESIGN.md, skills/ row), so a benchmark can
measure each choice:

- ``advice_traces``: ``"cut"`` -- an advised action that is not greedy is exploratory for
  Watkins Q(lambda) and cuts the eligibility traces (the advice then reaches only the one
  pair it was taken in); ``"keep"`` -- the advised action is treated as on-policy, the
  traces run through it and the next reward flows back along the advised path.
- ``advice_steps``: a semi-autonomous episode asks at most that many questions and then
  goes on alone, so an advisor that is wrong cannot keep every episode from the target
  (and L_ave from rising): the learner still converges.
- ``ask_without_history``: whether a CQ(lambda) learner asks while it has fewer than N
  episodes behind it (L_ave has no history yet); False keeps it autonomous until N
  episodes are done.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Mapping

from core.errors import LearnerParamsError, shown
from core.params import read_overrides, value_like

ADVICE_TRACES = ("cut", "keep")
TRACE_KINDS = ("accumulating", "replacing")


@dataclass(frozen=True)
class LearnerParams:
    """Parameters of one learner (units: episodes, steps; rates are unitless)."""

    alpha: float = 0.95               # learning rate, (0, 1]
    gamma: float = 0.99               # discount, [0, 1]
    lam: float = 0.5                  # trace decay lambda, [0, 1]
    epsilon: float = 0.1              # exploration probability of epsilon-greedy, [0, 1]
    epsilon_decay: float = 1.0        # epsilon *= this after each episode, (0, 1]
    epsilon_min: float = 0.0          # floor of the decayed epsilon, [0, epsilon]
    traces: str = "accumulating"      # "accumulating" (e += 1, the seed's) or "replacing" (e = 1)
    window_episodes: int = 2          # N: episodes averaged in L_ave, >= 1
    threshold: float = 0.5            # Lambda: below it the robot asks for advice, [0, 1]
    advice_traces: str = "cut"        # see the module docstring
    ask_without_history: bool = True  # ask while fewer than N episodes are done
    share_every_episodes: int = 1     # multi-learner: the gatherer takes its peers' best Q each k episodes
    advice_steps: int = 100           # questions a semi-autonomous episode asks at most (then it goes on alone)

    def __post_init__(self):
        check_params(self)

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any] | None, *, source: str = "learner params") -> "LearnerParams":
        """Defaults with ``data``'s overrides; unknown names and wrong kinds raise ``LearnerParamsError``."""
        if not data:
            return cls()
        if not isinstance(data, Mapping):
            raise LearnerParamsError(f"{source}: expected a mapping of parameter -> value, got {shown(data)}")
        known = {f.name: f for f in fields(cls)}
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise LearnerParamsError(f"{source}: unknown learner parameters {unknown}; known: {', '.join(known)}")
        values = {}
        for name, value in data.items():
            base = known[name].default
            if isinstance(base, bool):
                if not isinstance(value, bool):
                    raise LearnerParamsError(f"{source}: {name}: expected true or false, got {shown(value)}")
                values[name] = value
            elif isinstance(base, str):
                values[name] = value
            else:
                values[name] = value_like(base, value, f"{source}: {name}", LearnerParamsError)
        return cls(**values)

    @classmethod
    def from_yaml(cls, path: str | Path) -> "LearnerParams":
        return read_overrides(path, what="learner parameters", error=LearnerParamsError,
                              build=lambda data, source: cls.from_mapping(data, source=source))

    def as_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _in_range(params: LearnerParams, name: str, low: float, high: float, *, low_open: bool = False) -> None:
    value = getattr(params, name)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise LearnerParamsError(f"LearnerParams.{name}: expected a number, got {shown(value)}")
    below = value <= low if low_open else value < low
    if below or value > high or value != value:
        bracket = "(" if low_open else "["
        raise LearnerParamsError(f"LearnerParams.{name}: expected a value in {bracket}{low}, {high}], got {shown(value)}")


def check_params(params: LearnerParams) -> None:
    """Raise ``LearnerParamsError`` naming the first value out of its range."""
    _in_range(params, "alpha", 0.0, 1.0, low_open=True)
    _in_range(params, "gamma", 0.0, 1.0)
    _in_range(params, "lam", 0.0, 1.0)
    _in_range(params, "epsilon", 0.0, 1.0)
    _in_range(params, "epsilon_decay", 0.0, 1.0, low_open=True)
    _in_range(params, "epsilon_min", 0.0, 1.0)
    _in_range(params, "threshold", 0.0, 1.0)
    for name in ("window_episodes", "share_every_episodes", "advice_steps"):
        value = getattr(params, name)
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise LearnerParamsError(f"LearnerParams.{name}: expected an integer >= 1, got {shown(value)}")
    if params.traces not in TRACE_KINDS:
        raise LearnerParamsError(f"LearnerParams.traces: expected one of {list(TRACE_KINDS)}, got {shown(params.traces)}")
    if params.advice_traces not in ADVICE_TRACES:
        raise LearnerParamsError(f"LearnerParams.advice_traces: expected one of {list(ADVICE_TRACES)}, "
                                 f"got {shown(params.advice_traces)}")
    if not isinstance(params.ask_without_history, bool):
        raise LearnerParamsError(f"LearnerParams.ask_without_history: expected true or false, "
                                 f"got {shown(params.ask_without_history)}")
