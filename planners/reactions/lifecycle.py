"""How long a told fact stays true: what retracts each fact the reactions tell.

A reaction tells the KB what a failure showed (``occludes(O, T)`` after a blocked pick,
``unreachable_from(I, F)``, ``not_found(I, F)``, ``base_blocked(R, T)``, ...). Such a fact is
about the world as it stood then; once an item it names was moved by the robot, or seen
again elsewhere, the geometry (the KB's computed relations) says what holds, and the told
fact would make the planner insist on a cure that is no longer needed. What ends each fact
is data, the ``lifecycle`` part of ``recovery.yaml`` (its format is described there):

- ``moved``: the robot moved the item (an action whose kind and outcome ``moves_item`` lists:
  a pick that took it, a release or relocation that set it down or let it fall);
- ``displaced``: a perception newer than the fact puts the item more than ``moved_m`` from
  where it was believed when the fact was told, or last seen if its pose was forgotten then
  (a neighbour's grasp pushed it, it fell over); for the robot, its base pose (odometry):
  the base stands elsewhere, the arm sees and reaches from another viewpoint;
- ``seen``: any perception of the item newer than the fact.

``kept_while_held`` names arguments whose item, while in the hand, is not ended by its own
``moved``: an occluder being carried aside is still what the plan clears out of the way
(its release ends the fact). Events of the other arguments still apply; and a held item's
perception is of the hand, so it never ends a fact by ``displaced`` or ``seen``.
``Ledger`` remembers, per told fact, the beliefs of its items at the tell.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from core.errors import DomainError
from planners.actions import Cause, Outcome

EVENTS = ("moved", "displaced", "seen")
DEFAULT_MOVED_M = 0.03  # used when recovery.yaml gives no moved_m
_OUTCOME_WORDS = ("success", "default")  # besides the causes, in moves_item


@dataclass(frozen=True)
class FactLife:
    """One told fact's lifetime: the role of each argument, the events that end it."""

    name: str
    args: tuple[str, ...]
    retracted_by: dict[str, tuple[int, ...]]  # event -> argument positions it watches
    kept_while_held: tuple[int, ...] = ()


@dataclass(frozen=True)
class Lifecycle:
    """The ``lifecycle`` part of a recovery table (``parse_lifecycle``)."""

    facts: dict[str, FactLife] = field(default_factory=dict)
    moves_item: dict[str, frozenset] = field(default_factory=dict)  # kind -> {"success", Cause, "default"}
    moved_m: float = DEFAULT_MOVED_M

    def moves(self, kind: str, outcome: Outcome | None) -> bool:
        """Whether an action of ``kind`` ending with ``outcome`` (None: success) moved its item."""
        ends = self.moves_item.get(kind, frozenset())
        if outcome is None or outcome.success:
            return "success" in ends
        return outcome.cause in ends or "default" in ends


def parse_lifecycle(data: Any, path: Path | None) -> Lifecycle:
    """Check the ``lifecycle`` mapping of ``recovery.yaml``; DomainError names the field."""
    if data is None:
        return Lifecycle()
    _expect(isinstance(data, dict), path, "lifecycle", "a mapping with facts, moves_item, moved_m", data)
    unknown = sorted(set(map(str, data)) - {"facts", "moves_item", "moved_m"})
    _expect(not unknown, path, "lifecycle", "only the fields facts, moves_item, moved_m", unknown)
    moved_m = data.get("moved_m", DEFAULT_MOVED_M)
    _expect(isinstance(moved_m, (int, float)) and not isinstance(moved_m, bool) and moved_m > 0,
            path, "lifecycle.moved_m", "a distance in metres > 0", moved_m)
    facts = {name: _fact(name, entry, path) for name, entry in (data.get("facts") or {}).items()}
    moves = data.get("moves_item") or {}
    _expect(isinstance(moves, dict), path, "lifecycle.moves_item", "a mapping kind -> outcomes", moves)
    causes = {c.name: c for c in Cause}
    moves_item = {}
    for kind, ends in moves.items():
        where = f"lifecycle.moves_item.{kind}"
        _expect(isinstance(ends, list), path, where, "a list of outcomes", ends)
        bad = [e for e in ends if e not in causes and e not in _OUTCOME_WORDS]
        _expect(not bad, path, where, f"outcomes among {', '.join(_OUTCOME_WORDS)}, {', '.join(causes)}", bad)
        moves_item[str(kind)] = frozenset(causes.get(e, e) for e in ends)
    return Lifecycle(facts, moves_item, float(moved_m))


def _fact(name: Any, entry: Any, path: Path | None) -> FactLife:
    where = f"lifecycle.facts.{name}"
    _expect(isinstance(entry, dict), path, where, "a mapping with args, retracted_by, kept_while_held", entry)
    unknown = sorted(set(map(str, entry)) - {"args", "retracted_by", "kept_while_held"})
    _expect(not unknown, path, where, "only the fields args, retracted_by, kept_while_held", unknown)
    args = entry.get("args")
    _expect(isinstance(args, list) and args and len(set(args)) == len(args) and all(isinstance(a, str) for a in args),
            path, f"{where}.args", "a list of distinct argument roles", args)
    events = entry.get("retracted_by") or {}
    _expect(isinstance(events, dict), path, f"{where}.retracted_by", "a mapping event -> argument roles", events)
    retracted_by = {}
    for event, roles in events.items():
        _expect(event in EVENTS, path, f"{where}.retracted_by.{event}", f"an event among {', '.join(EVENTS)}", event)
        retracted_by[event] = _positions(roles, args, path, f"{where}.retracted_by.{event}")
    kept = _positions(entry.get("kept_while_held") or [], args, path, f"{where}.kept_while_held")
    return FactLife(str(name), tuple(args), retracted_by, kept)


def _positions(roles: Any, args: list[str], path: Path | None, where: str) -> tuple[int, ...]:
    _expect(isinstance(roles, list) and all(r in args for r in roles), path, where,
            f"a list of argument roles among {', '.join(args)}", roles)
    return tuple(args.index(r) for r in roles)


def _expect(ok: bool, path: Path | None, where: str, expected: str, got: Any) -> None:
    if not ok:
        raise DomainError(f"{path or 'recovery table'}: {where}: expected {expected}, got {got!r}")


@dataclass
class Ledger:
    """The told facts of one Task Manager with the beliefs of their items at the tell.

    ``told`` after each tell; ``moved(item)`` when the robot moved an item; ``sweep()``
    after each action (perceptions newer than a fact may end it).
    """

    kb: Any
    lifecycle: Lifecycle
    stamps: dict[tuple[str, tuple[str, ...]], dict[int, tuple[float, tuple[float, ...]] | None]] = \
        field(default_factory=dict)

    def told(self, name: str, args: tuple[str, ...]) -> None:
        life = self.lifecycle.facts.get(name)
        if life is None:
            return
        watched = {p for event in ("displaced", "seen") for p in life.retracted_by.get(event, ())}
        self.stamps[(name, tuple(args))] = {p: self._belief(args[p], last_known=True) for p in sorted(watched)}

    def retract(self, name: str, *pattern: str) -> None:
        """Retract told facts matching ``pattern`` (capitalised: any value) and forget their stamps."""
        self.kb.retract(name, *pattern)
        for key in [k for k in self.stamps if k[0] == name and _matches(k[1], pattern)]:
            del self.stamps[key]

    def moved(self, item: str) -> None:
        """The robot moved ``item``: every fact watching it for ``moved`` ends (told by anyone),
        except where it is an argument kept while held and is in the hand."""
        held = self._held(item)
        for life in self.lifecycle.facts.values():
            for position in life.retracted_by.get("moved", ()):
                if held and position in life.kept_while_held:
                    continue
                pattern = [f"A{k}" for k in range(len(life.args))]
                pattern[position] = item
                for answer in self.kb.ask(life.name, *pattern):
                    # a computed answer: nothing told, nothing retracted
                    self.retract(life.name, *(answer.get(p, p) for p in pattern))

    def sweep(self) -> None:
        """End the facts whose items were perceived since (``seen``) or elsewhere (``displaced``);
        a held item's perception is of the hand, not of where it stands: it ends nothing."""
        for (name, args), stamps in list(self.stamps.items()):
            life = self.lifecycle.facts[name]
            for event in ("seen", "displaced"):
                if any(self._perceived_since(args[p], stamps.get(p), moved=event == "displaced")
                       for p in life.retracted_by.get(event, ())):
                    self.retract(name, *args)
                    break

    def _held(self, item: str) -> bool:
        return bool(self.kb.ask("grasped_by", item, "H"))

    def _perceived_since(self, item: str, stamp: tuple[float, tuple[float, ...]] | None, *, moved: bool) -> bool:
        now = self._belief(item)
        if now is None or self._held(item):
            return False  # not seen, or in the hand: its pose says nothing about where it stands
        if stamp is None:
            return True  # told before it was ever seen: any sighting is news
        if now[0] <= stamp[0]:
            return False
        return not moved or math.dist(now[1], stamp[1]) > self.lifecycle.moved_m

    def _belief(self, name: str, *, last_known: bool = False) -> tuple[float, tuple[float, ...]] | None:
        """(time, position) of the current belief of ``name``: a perceived item's pose, the
        robot's base pose; ``last_known``: for an item whose pose was forgotten (a failed pick
        forgets it), where it was last seen (a stamp to tell "seen elsewhere" from "seen again")."""
        belief = self.kb.belief(name)  # None for what is never perceived (a place, a robot)
        if belief is not None:
            return float(belief["time"]), tuple(float(v) for v in belief["pose"].position)
        kinds = ("BaseMotion", "VisualObjectPerception", "Releasing") if last_known else ("BaseMotion",)
        for event in reversed(self.kb.events(name)):
            if event["type"] in kinds and "pose" in event:
                return float(event["time"]), tuple(float(v) for v in event["pose"]["position"])
        return None


def _matches(args: tuple[str, ...], pattern: tuple[str, ...]) -> bool:
    return all(p[:1].isupper() or p == a for a, p in zip(args, pattern))
