"""The action library (paper III.B.4 (A)): symbolic actions split into atomic steps.

The decomposition is data (``tmi/actions.yaml``), not if-chains: each action lists its
parameters and the steps the executor runs, each step naming a primitive. A new action
that is a mix of the known primitives needs a new entry in the file, not new code.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path

import yaml

from core.errors import DomainError

__all__ = ["PRIMITIVES", "GOALS", "StepSpec", "ActionSpec", "ActionLibrary", "load_library", "DEFAULT_LIBRARY"]

DEFAULT_LIBRARY = Path(__file__).with_name("actions.yaml")

#: what the executor can run; a step naming anything else is rejected at load time
PRIMITIVES = frozenset(
    {
        "base_plan",
        "base_approach",
        "point_camera",
        "perceive",
        "arm_plan",
        "gripper_close",
        "gripper_open",
        "check_grasp",
        "check_release",
        "skill",  # a learned skill run by the wired skill runner (tmi.interfaces.SkillRunner)
        "dock_servo",
        "charge",
    }
)
#: the goal poses tmi.poses / tmi.grasps know how to compute
GOALS = frozenset(
    {"ready", "pregrasp", "grasp", "lift", "postgrasp", "prerelease", "release", "retreat", "base_goal", "viewpoint",
     "thread"}   # thread: along a peg with the aperture around it (tmi/actions/hang_on.py)
)
_HANDLER = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$")
_ACTION_FIELDS = frozenset({"params", "steps", "yaw_variation", "handler"})
_NEEDS_GOAL = frozenset({"arm_plan", "base_plan", "base_approach", "point_camera"})


@dataclass(frozen=True)
class StepSpec:
    """One atomic step: its name, the primitive that runs it and the goal it moves to."""

    name: str
    primitive: str
    goal: str = ""
    held: bool = False
    near: bool = False


@dataclass(frozen=True)
class ActionSpec:
    """A symbolic action's parameters and its decomposition into steps."""

    name: str
    params: tuple[str, ...]
    steps: tuple[StepSpec, ...]
    yaw_variation: bool = False
    alternatives: tuple[tuple[str, ...], ...] = ()  # other signatures, chosen by arity
    handler: str = ""  # "module:Class" of the TMI handler that performs it (tmi.actions.base.ActionHandler)

    @property
    def signatures(self) -> tuple[tuple[str, ...], ...]:
        return (self.params,) + tuple(self.alternatives)

    def bind(self, args) -> dict[str, str]:
        """Map the action's arguments to parameter names (``item``, ``place``, ...)."""
        args = tuple(args)
        for params in self.signatures:
            if len(params) == len(args):
                return dict(zip(params, args))
        expected = " or ".join(f"{len(p)} ({', '.join(p)})" for p in self.signatures)
        raise DomainError(f"{self.name}: expected {expected} arguments, got {list(args)}")

    def steps_with(self, primitive: str) -> tuple[StepSpec, ...]:
        return tuple(s for s in self.steps if s.primitive == primitive)


class ActionLibrary:
    """Action specs by name; an unknown action raises an error listing the known ones."""

    def __init__(self, specs: dict[str, ActionSpec], source: str = "<memory>"):
        self._specs = dict(specs)
        self.source = source

    def __contains__(self, name: str) -> bool:
        return name in self._specs

    def __getitem__(self, name: str) -> ActionSpec:
        try:
            return self._specs[name]
        except KeyError:
            raise DomainError(
                f"unknown action {name!r} in the TMI library {self.source}; known: {', '.join(sorted(self._specs))}"
            ) from None

    def names(self) -> list[str]:
        return sorted(self._specs)

    def with_params(self, name: str, params) -> "ActionLibrary":
        """A copy whose ``name`` takes ``params`` (to follow a PDDL domain's parameter list)."""
        spec = self[name]
        specs = dict(self._specs)
        specs[name] = replace(spec, params=tuple(params))
        return ActionLibrary(specs, self.source)


def _step(action: str, index: int, raw, source: str) -> StepSpec:
    where = f"{source}: {action}.steps[{index}]"
    if not isinstance(raw, dict):
        raise DomainError(f"{where}: expected a mapping with name and primitive, got {raw!r}")
    unknown = set(raw) - {"name", "primitive", "goal", "held", "near"}
    if unknown:
        raise DomainError(f"{where}: unknown fields {sorted(unknown)}; expected name, primitive, goal, held, near")
    primitive = raw.get("primitive")
    if primitive not in PRIMITIVES:
        raise DomainError(f"{where}.primitive: expected one of {', '.join(sorted(PRIMITIVES))}, got {primitive!r}")
    goal = raw.get("goal", "")
    if primitive in _NEEDS_GOAL and goal not in GOALS:
        raise DomainError(f"{where}.goal: expected one of {', '.join(sorted(GOALS))}, got {goal!r}")
    name = raw.get("name") or f"{primitive}_{index}"
    return StepSpec(str(name), primitive, str(goal or ""), bool(raw.get("held", False)), bool(raw.get("near", False)))


def load_library(path: str | Path | None = None) -> ActionLibrary:
    """Load and validate an action library file (default: ``tmi/actions.yaml``).

    Raises ``DomainError`` naming the file, the field and what was expected.
    """
    path = Path(path) if path else DEFAULT_LIBRARY
    source = path.name
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise DomainError(f"{source}: not valid YAML: {error}") from None
    if not isinstance(data, dict) or not data:
        raise DomainError(f"{source}: expected a mapping of action name -> {{params, steps}}")
    specs = {}
    for name, raw in data.items():
        if not isinstance(raw, dict):
            raise DomainError(f"{source}: {name}: expected a mapping with params and steps, got {raw!r}")
        unknown = set(raw) - _ACTION_FIELDS
        if unknown:
            raise DomainError(f"{source}: {name}: unknown fields {sorted(unknown)}; expected {', '.join(sorted(_ACTION_FIELDS))}")
        handler = raw.get("handler")
        if not isinstance(handler, str) or not _HANDLER.match(handler):
            raise DomainError(f"{source}: {name}.handler: expected 'package.module:Class' of a TMI handler, got {handler!r}")
        params = raw.get("params")
        signatures = params if isinstance(params, list) and params and isinstance(params[0], list) else [params]
        for sig in signatures:
            if not isinstance(sig, list) or not all(isinstance(p, str) for p in sig):
                raise DomainError(
                    f"{source}: {name}.params: expected a list of parameter names (or of such lists), got {params!r}"
                )
        steps = raw.get("steps")
        if not isinstance(steps, list) or not steps:
            raise DomainError(f"{source}: {name}.steps: expected a non-empty list of steps, got {steps!r}")
        specs[name] = ActionSpec(
            str(name),
            tuple(signatures[0]),
            tuple(_step(name, i, s, source) for i, s in enumerate(steps)),
            bool(raw.get("yaw_variation", False)),
            tuple(tuple(sig) for sig in signatures[1:]),
            handler,
        )
    return ActionLibrary(specs, source)
