"""Goal input: parse a PDDL goal formula into ground atoms and check it before planning.

A goal comes from users (``Engine.post_goal``, ``knowplan plan``), so everything about it
is checked before a planner sees it: it is a ``str`` of at most ``MAX_GOAL_CHARS``
characters of valid text, nested at most ``MAX_GOAL_DEPTH`` deep (the parser keeps its own
stack, so no depth reaches Python's recursion limit), every symbol is a PDDL name, every
predicate is the domain's with its arity, and every argument is a known object of the
type the predicate's parameter asks for (a place where an item is expected is refused
here, not as a unified-planning type error).

``contradiction`` finds goals no state can satisfy by the invariants the PDDL domain does
not enforce itself (its actions are relaxed: ``FindObj`` adds ``on`` without deleting the
item's other places), read from ``invariants.yaml`` beside the domain file.
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from core.errors import DomainError, shown

NAME_PATTERN = re.compile(r"[a-z][a-z0-9_-]*\Z")
MAX_GOAL_CHARS = 100_000  # ~4,000 atoms; a longer "goal" is not one a user typed
MAX_GOAL_DEPTH = 100      # (and (and ...)) levels; deeper is refused before parsing
_TOKEN = re.compile(r"\(|\)|[^\s()]+")

Atom = tuple[str, ...]


def check_name(value: Any, what: str = "name") -> str:
    """Return ``value`` if it is a safe PDDL symbol, else raise DomainError naming it.

    Why: names come from users and scene files; only ``[a-z][a-z0-9_-]*`` reaches a planner.
    """
    if not isinstance(value, str) or not NAME_PATTERN.match(value):
        raise DomainError(f"Invalid {what} {shown(value)}: expected a PDDL symbol matching [a-z][a-z0-9_-]*")
    return value


def check_goal_text(goal: Any) -> str:
    """``goal`` if it is a non-empty ``str`` of valid text within ``MAX_GOAL_CHARS``, else DomainError."""
    if not isinstance(goal, str):
        raise DomainError(f"goal: expected a PDDL formula string such as '(on item place)', "
                          f"got {type(goal).__name__} {shown(goal)}")
    if not goal.strip():
        raise DomainError(f"goal: expected a PDDL formula such as '(on item place)', got {shown(goal)}")
    if len(goal) > MAX_GOAL_CHARS:
        raise DomainError(f"goal: {len(goal)} characters long; expected at most {MAX_GOAL_CHARS}")
    try:
        goal.encode("utf-8")
    except UnicodeEncodeError as error:
        raise DomainError(f"goal {shown(goal)}: character {error.start} is not valid text "
                          f"(a lone surrogate); expected a PDDL formula") from None
    return goal


def parse_goal(goal: str, domain: Any, objects: dict[str, str]) -> list[Atom]:
    """Parse ``(pred a b)`` or ``(and (..) (..))`` into ground atoms, checking every name and type.

    ``domain`` is a ``planners.task.Domain``; ``objects`` maps ids to their PDDL types.
    Raises DomainError naming the goal and what was expected.
    """
    check_goal_text(goal)
    tokens = _TOKEN.findall(goal.lower())
    atoms = _parse_tokens(tokens, goal)
    signatures = predicate_signatures(domain)
    parents = type_parents(domain)
    for atom in atoms:
        _check_atom(atom, signatures, parents, objects, goal)
    return atoms


def _parse_tokens(tokens: list[str], goal: str) -> list[Atom]:
    """The atoms of ``formula := (pred arg*) | (and formula*)``, with an explicit stack."""
    atoms: list[Atom] = []
    depth, i = 0, 0  # depth: open (and ...) levels around token i
    while True:
        if i >= len(tokens) or tokens[i] != "(":
            raise DomainError(f"Goal {shown(goal)}: expected '(' at token {i}")
        if i + 1 < len(tokens) and tokens[i + 1] == "and":
            depth += 1
            if depth > MAX_GOAL_DEPTH:
                raise DomainError(f"Goal {shown(goal)}: nested deeper than {MAX_GOAL_DEPTH} levels of 'and'")
            i += 2
        else:
            end = i + 1
            while end < len(tokens) and tokens[end] not in "()":
                end += 1
            if end >= len(tokens) or tokens[end] != ")" or end == i + 1:
                raise DomainError(f"Goal {shown(goal)}: expected an atom '(predicate object ...)' "
                                  f"(only 'and' of atoms is supported)")
            atoms.append(tuple(tokens[i + 1:end]))
            i = end + 1
        while depth and i < len(tokens) and tokens[i] == ")":  # close finished (and ...) levels
            depth, i = depth - 1, i + 1
        if depth == 0:
            break
        if i >= len(tokens):
            raise DomainError(f"Goal {shown(goal)}: unbalanced parentheses")
    if i != len(tokens):
        raise DomainError(f"Goal {shown(goal)}: unexpected text after the formula: {shown(' '.join(tokens[i:]))}")
    if not atoms:
        raise DomainError(f"Goal {shown(goal)}: has no atoms; expected at least one '(predicate object ...)'")
    return atoms


def predicate_signatures(domain: Any) -> dict[str, tuple[str, ...]]:
    """Predicate name -> the PDDL type name of each parameter."""
    return {f.name: tuple(p.type.name for p in f.signature) for f in domain.problem.fluents}


def type_parents(domain: Any) -> dict[str, str | None]:
    """PDDL type name -> its parent type's name (None at the root)."""
    return {t.name: (t.father.name if t.father is not None else None) for t in domain.problem.user_types}


def is_subtype(name: str | None, wanted: str, parents: dict[str, str | None]) -> bool:
    seen: set[str] = set()
    while name is not None and name not in seen:
        if name == wanted:
            return True
        seen.add(name)
        name = parents.get(name)
    return wanted == "object"


def _check_atom(atom: Atom, signatures: dict[str, tuple[str, ...]], parents: dict[str, str | None],
                objects: dict[str, str], goal: str) -> None:
    name, args = atom[0], atom[1:]
    for value in atom:
        check_name(value, "symbol in goal")
    if name not in signatures:
        raise DomainError(f"Goal {shown(goal)}: unknown predicate {name!r}; known: {', '.join(sorted(signatures))}")
    wanted = signatures[name]
    if len(args) != len(wanted):
        raise DomainError(f"Goal {shown(goal)}: {name} takes {len(wanted)} arguments, got {len(args)}")
    for index, (arg, expected) in enumerate(zip(args, wanted), start=1):
        if arg not in objects:
            known = sorted(objects)
            listed = ", ".join(known[:40]) + (f", ... ({len(known)} objects)" if len(known) > 40 else "")
            raise DomainError(f"Goal {shown(goal)}: unknown object {arg!r}; known: {listed}")
        if not is_subtype(objects[arg], expected, parents):
            raise DomainError(f"({' '.join(atom)}): argument {index} of {name} must be {_a(expected)}, "
                              f"{arg} is {_a(objects[arg])}")


def _a(word: str) -> str:
    return f"{'an' if word[:1] in 'aeiou' else 'a'} {word}"


# -- consistency ------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _invariants(path: Path) -> tuple[dict[str, int], tuple[tuple[str, str], ...]]:
    """``(single_valued, exclusive)`` of ``invariants.yaml`` beside the domain file ``path``."""
    file = path.parent / "invariants.yaml"
    data = yaml.safe_load(file.read_text()) if file.is_file() else None
    data = data or {}
    if not isinstance(data, dict) or set(data) - {"single_valued", "exclusive"}:
        raise DomainError(f"{file}: expected a mapping with keys single_valued and exclusive")
    single = data.get("single_valued") or {}
    exclusive = data.get("exclusive") or []
    if not isinstance(single, dict) or not all(isinstance(k, int) and not isinstance(k, bool) and k >= 0
                                               for k in single.values()):
        raise DomainError(f"{file}: single_valued: expected predicate -> number of key arguments (>= 0)")
    if not isinstance(exclusive, list) or not all(isinstance(p, list) and len(p) == 2 for p in exclusive):
        raise DomainError(f"{file}: exclusive: expected a list of [predicate, predicate] pairs")
    names = [*single, *(name for pair in exclusive for name in pair)]
    if not all(isinstance(name, str) for name in names):  # YAML 1.1 reads a bare `on` as True
        raise DomainError(f"{file}: expected predicate names (quote \"on\"), got {shown(names)}")
    return dict(single), tuple((a, b) for a, b in exclusive)


def contradiction(atoms: list[Atom], domain: Any) -> str | None:
    """Why no state satisfies all ``atoms`` together (by the domain's invariants), or None.

    ``single_valued: {on: 1}``: two ``on`` atoms with the same first argument and another
    place contradict; ``exclusive: [[holding, on]]``: ``holding X`` and ``on X ...`` do.
    """
    single, exclusive = _invariants(Path(domain.path))
    distinct = sorted(set(atoms))
    for position, first in enumerate(distinct):
        for second in distinct[position + 1:]:
            if first[0] == second[0] and first[0] in single:
                keys = single[first[0]]
                if first[1:keys + 1] == second[1:keys + 1] and first[keys + 1:] != second[keys + 1:]:
                    subject = " ".join(first[:keys + 1])
                    return f"({' '.join(first)}) and ({' '.join(second)}) cannot hold together: " \
                           f"{subject} has one value at a time"
            pair = (first[0], second[0])
            if len(first) > 1 and len(second) > 1 and first[1] == second[1] \
                    and (pair in exclusive or pair[::-1] in exclusive):
                return f"({' '.join(first)}) and ({' '.join(second)}) cannot hold together"
    return None
