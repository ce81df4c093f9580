"""What the Task Manager does after each action, per domain: ``recovery.yaml`` beside the PDDL.

The file gives every action a role (its kind, and which PDDL parameter is the item, the
place, the base target, ...) and, per kind and failure cause, the reaction: which facts
are told to the KB (steps named in ``STEPS``, carried out by ``planners.reactions.reactor``) and
whether the goal is replanned; its ``lifecycle`` says what retracts each told fact
(``planners.reactions.lifecycle``). The format is described at the top of
``domains/pddl/fulfillment/recovery.yaml``. Adding an action to a domain takes a PDDL
operator and an entry here (and in ``annotations.yaml`` for its sentence), no Python.

Example::

    table = load_recovery(load_domain("fulfillment"))
    role = table.role(action)                      # PickObject(robot_1, coffee_can_1, display_1)
    role.kind, role.value(action, "item")          # ('pick', 'coffee_can_1')
    table.reaction(action, Cause.OUT_OF_REACH).tell   # ('detour_unreachable', 'unreachable_from', ...)
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from core.errors import DomainError
from planners.actions import Action, Cause
from planners.reactions.lifecycle import Lifecycle, parse_lifecycle

FILE_NAME = "recovery.yaml"
MOVE = "move"  # the kind of the base motion: detours apply to it; no move = fixed-base arm
FIND = "find"  # the kind of looking for an item: it moves nothing
SUCCESS, DEFAULT = "success", "default"  # reaction keys besides the causes
ROLES = ("robot", "item", "place", "target", "beneficiary", "onto")  # onto: the item PlaceOn / HangOn put it on
STEPS: dict[str, tuple[str, ...]] = {  # step -> the roles it reads (see recovery.yaml)
    "not_found": ("item", "place"),
    "occludes": ("item",),
    "unreachable_from": ("item", "place"),
    "forget_pose": ("item",),
    "forget_base_near": ("robot",),
    "no_release": ("robot", "place"),
    "moved_for_hidden": ("item",),
    "moved_for_beneficiary": ("item", "beneficiary"),
    "base_blocked": ("robot", "target"),
    "detour_unreachable": ("robot",),
    "base_near": ("robot", "target"),
    "released": ("item",),
    "uncovered": ("item", "beneficiary", "place"),
    "forget_onto": ("onto",),
    "heaped_over": ("item",),
}
_KIND = re.compile(r"[a-z][a-z0-9_]*\Z")


@dataclass(frozen=True)
class ActionRole:
    """One action's role: its kind and where each role's value sits in the executive args.

    ``params`` maps role -> PDDL parameter name; ``index`` role -> position in
    ``Action.args`` (the order annotations.yaml passes the parameters to the executive).
    """

    action: str  # the executive action name
    pddl: str  # the PDDL action name
    kind: str
    params: dict[str, str]
    index: dict[str, int]

    def value(self, action: Action, role: str) -> str | None:
        """The argument of ``action`` bound to ``role`` (None if this action has no such role)."""
        position = self.index.get(role)
        return None if position is None else action.args[position]

    def with_value(self, action: Action, role: str, value: str) -> Action:
        """``action`` with the argument of ``role`` replaced (e.g. a detoured base target)."""
        args = list(action.args)
        args[self.index[role]] = value
        return Action(action.name, tuple(args), action.annotation)


@dataclass(frozen=True)
class Reaction:
    """Steps to carry out (``when_held`` instead if the item is still held) and whether to replan."""

    tell: tuple[str, ...] = ()
    when_held: tuple[str, ...] | None = None
    replan: bool = True

    def steps(self, held: bool) -> tuple[str, ...]:
        return self.when_held if held and self.when_held is not None else self.tell


NO_REACTION = Reaction()


@dataclass(frozen=True)
class RecoveryTable:
    """The roles and reactions of one domain (``load_recovery``)."""

    path: Path | None
    roles: dict[str, ActionRole] = field(default_factory=dict)  # executive name -> role
    reactions: dict[str, dict[Any, Reaction]] = field(default_factory=dict)  # kind -> Cause|"success"|"default"
    lifecycle: Lifecycle = field(default_factory=Lifecycle)  # what retracts each told fact

    @property
    def mobile(self) -> bool:
        """True when the domain moves a base (it has an action of kind ``move``)."""
        return any(role.kind == MOVE for role in self.roles.values())

    def role(self, action: Action) -> ActionRole | None:
        return self.roles.get(action.name)

    def reaction(self, action: Action, cause: Cause | str | None) -> Reaction:
        """The reaction to ``cause`` (a Cause, ``"success"`` or None) at ``action``."""
        role = self.role(action)
        if role is None:
            return NO_REACTION
        table = self.reactions.get(role.kind, {})
        if cause == SUCCESS:
            return table.get(SUCCESS, NO_REACTION)
        return table.get(cause, table.get(DEFAULT, NO_REACTION))


def load_recovery(domain: Any) -> RecoveryTable:
    """Read and check ``recovery.yaml`` beside ``domain`` (a ``planners.task.Domain``).

    No file: no roles, every failure is replanned without telling the KB anything.
    Raises DomainError naming the file, the field and what was expected.
    """
    path = Path(domain.path).parent / FILE_NAME
    if not path.is_file():
        return RecoveryTable(None)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise DomainError(f"{path}: does not parse as YAML: {error}") from error
    return parse_recovery(data, domain, path)


def parse_recovery(data: Any, domain: Any, path: Path) -> RecoveryTable:
    """Check the loaded YAML ``data`` against ``domain`` and build the table."""
    data = {} if data is None else data
    _mapping(data, path, "top level", {"actions", "reactions", "lifecycle"})
    roles = _roles(data.get("actions") or {}, domain, path)
    kinds = {role.kind for role in roles.values()}
    reactions = {}
    entries = data.get("reactions") or {}
    _mapping(entries, path, "reactions")
    for kind, table in entries.items():
        if kind not in kinds:
            raise DomainError(f"{path}: reactions.{kind}: no action has kind {kind!r}; kinds: {', '.join(sorted(kinds))}")
        reactions[kind] = _reactions(table, path, f"reactions.{kind}")
    for role in roles.values():
        for when, reaction in reactions.get(role.kind, {}).items():
            for step in reaction.tell + (reaction.when_held or ()):
                missing = [r for r in STEPS[step] if r not in role.params]
                if missing:
                    raise DomainError(
                        f"{path}: reactions.{role.kind}.{_when_name(when)}: step {step!r} needs the role(s) "
                        f"{', '.join(missing)}; actions.{role.pddl}.params binds {', '.join(role.params) or 'none'}")
            if reaction.when_held is not None and "item" not in role.params:
                raise DomainError(f"{path}: reactions.{role.kind}.{_when_name(when)}.when_held: expected only for actions "
                                  f"with an item; actions.{role.pddl}.params has none")
    lifecycle = parse_lifecycle(data.get("lifecycle"), path)
    for kind in lifecycle.moves_item:
        if kind not in kinds:
            raise DomainError(f"{path}: lifecycle.moves_item.{kind}: no action has kind {kind!r}; "
                              f"kinds: {', '.join(sorted(kinds))}")
    return RecoveryTable(path, roles, reactions, lifecycle)


def _mapping(value: Any, path: Path, where: str, keys: set[str] | None = None) -> None:
    if not isinstance(value, dict):
        raise DomainError(f"{path}: {where}: expected a mapping, got {value!r}")
    unknown = sorted(set(map(str, value)) - keys) if keys is not None else []
    if unknown:
        raise DomainError(f"{path}: {where}: unknown field(s) {', '.join(unknown)}; expected {', '.join(sorted(keys))}")


def _roles(entries: Any, domain: Any, path: Path) -> dict[str, ActionRole]:
    _mapping(entries, path, "actions")
    actions = {a.name.lower(): a for a in domain.problem.actions}
    roles: dict[str, ActionRole] = {}
    for key, entry in entries.items():
        where = f"actions.{key}"
        action = actions.get(str(key).lower())
        if action is None:
            raise DomainError(f"{path}: {where}: unknown action; actions of {domain.name}: "
                              f"{', '.join(a.name for a in domain.problem.actions)}")
        _mapping(entry, path, where, {"kind", "params"})
        kind = entry.get("kind")
        if not isinstance(kind, str) or not _KIND.match(kind):
            raise DomainError(f"{path}: {where}.kind: expected a name such as move, find, pick, release, relocate; got {kind!r}")
        params = entry.get("params") or {}
        _mapping(params, path, f"{where}.params", set(ROLES))
        names = [p.name for p in action.parameters]
        passed = list(domain.annotations[action.name]["args"])  # what reaches the executive, in order
        bound, index = {}, {}
        for role, param in params.items():
            param = str(param).lstrip("?")
            if param not in names:
                raise DomainError(f"{path}: {where}.params.{role}: {param!r} is not a parameter of {action.name}; "
                                  f"expected one of {', '.join(names)}")
            if param not in passed:
                raise DomainError(f"{path}: {where}.params.{role}: {param!r} is not passed to the executive "
                                  f"(annotations.yaml {action.name}.args: {', '.join(passed)})")
            bound[role] = param
            index[role] = passed.index(param)
        executive = domain.annotations[action.name]["action"]
        role = ActionRole(executive, action.name, kind, bound, index)
        if executive in roles and (roles[executive].kind, roles[executive].index) != (kind, index):
            raise DomainError(f"{path}: {where}: executive action {executive!r} already has another role "
                              f"(actions.{roles[executive].pddl})")
        roles[executive] = role
    return roles


def _reactions(table: Any, path: Path, where: str) -> dict[Any, Reaction]:
    _mapping(table, path, where)
    causes = {c.name: c for c in Cause}
    result: dict[Any, Reaction] = {}
    for when, entry in table.items():
        if when in (SUCCESS, DEFAULT):
            key = when
        elif when in causes:
            key = causes[when]
        else:
            raise DomainError(f"{path}: {where}.{when}: unknown cause; expected one of "
                              f"{', '.join(causes)}, {SUCCESS} or {DEFAULT}")
        result[key] = _reaction(entry, path, f"{where}.{when}", success=when == SUCCESS)
    return result


def _reaction(entry: Any, path: Path, where: str, *, success: bool) -> Reaction:
    if isinstance(entry, list) or entry is None:
        entry = {"tell": entry or []}
    _mapping(entry, path, where, {"tell"} if success else {"tell", "when_held", "replan"})
    replan = entry.get("replan", True)
    if not isinstance(replan, bool):
        raise DomainError(f"{path}: {where}.replan: expected true or false, got {replan!r}")
    held = entry.get("when_held")
    return Reaction(_steps(entry.get("tell") or [], path, f"{where}.tell"),
                    None if held is None else _steps(held, path, f"{where}.when_held"), replan)


def _steps(steps: Any, path: Path, where: str) -> tuple[str, ...]:
    if not isinstance(steps, list):
        raise DomainError(f"{path}: {where}: expected a list of steps, got {steps!r}")
    for step in steps:
        if step not in STEPS:
            raise DomainError(f"{path}: {where}: unknown step {step!r}; expected one of {', '.join(STEPS)}")
    return tuple(steps)


def _when_name(when: Any) -> str:
    return when.name if isinstance(when, Cause) else str(when)
