"""Task planning through unified-planning: a PDDL domain, a state from the KB, a goal -> a Plan.

The domain file is parsed once per ``TaskPlanner``; each call builds the problem
with the unified-planning API from a ``SymbolicState`` (so user-supplied names are
never pasted into PDDL text, and are validated anyway) and asks the engine named
in the constructor, through UP's factory, for a plan. Objects enter the problem as
``planners.symbols`` symbols (``obj_<id>``, so an item called ``item`` or ``on`` cannot
clash with the domain's names) and the plan's actions come back with the ids.

Example::

    planner = TaskPlanner("fulfillment", engine="fast-downward")
    plan = planner.plan(symbolic_state(kb), "(on coffee_can_1 counter_1)")
    [str(a) for a in plan.actions]   # ['MoveBase(robot_1, counter_1, display_1)', ...]
"""

from __future__ import annotations

import contextlib
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import yaml

from core.errors import BackendError, DomainError, PlanNotFound
from core.paths import PDDL_DIR
from planners.actions import Action
from planners.goal_check import NAME_PATTERN, check_name, contradiction, parse_goal  # noqa: F401 (re-exported)
from planners.symbols import check_domain_names, from_symbol, to_symbol

_SOLVED = {"SOLVED_SATISFICING", "SOLVED_OPTIMALLY"}


_PLANNING_LOCK = threading.Lock()  # chdir is process-wide: one planning call at a time


@dataclass
class SymbolicState:
    """Objects with their PDDL types and the ground facts that hold (closed world).

    ``objects`` maps name -> PDDL type (``robot``, ``place``, ``item``); ``facts`` holds
    tuples such as ``("on", "coffee_can_1", "display_1")``. ``classes`` keeps the
    ontology class of each object for reports.
    """

    objects: dict[str, str] = field(default_factory=dict)
    facts: set[tuple[str, ...]] = field(default_factory=set)
    classes: dict[str, str] = field(default_factory=dict)

    def add_object(self, name: str, pddl_type: str, cls: str = "") -> None:
        self.objects[check_name(name, "object name")] = pddl_type
        if cls:
            self.classes[name] = cls

    def add(self, *fact: str) -> None:
        self.facts.add(tuple(fact))

    def holds(self, *fact: str) -> bool:
        return tuple(fact) in self.facts

    def of_type(self, pddl_type: str) -> list[str]:
        return sorted(n for n, t in self.objects.items() if t == pddl_type)


@dataclass
class Plan:
    """A sequence of executive actions with their annotations, and how it was found."""

    actions: list[Action]
    engine: str
    planning_time: float
    status: str = "SOLVED_SATISFICING"

    def __len__(self) -> int:
        return len(self.actions)

    def __str__(self) -> str:
        return ", ".join(str(a) for a in self.actions)


@dataclass
class Domain:
    """A parsed PDDL domain (as a UP problem without objects) and its annotations."""

    name: str
    path: Path
    problem: Any  # unified_planning.model.Problem holding only the domain
    annotations: dict[str, dict[str, Any]]

    def predicates(self) -> dict[str, int]:
        """Predicate name -> arity."""
        return {f.name: f.arity for f in self.problem.fluents}

    def types(self) -> list[str]:
        return [t.name for t in self.problem.user_types]


def _quiet_up() -> None:
    """Silence UP's credits banner (it would pollute stdout and JSON output)."""
    from unified_planning.shortcuts import get_environment

    get_environment().credits_stream = None


def _domain_path(name_or_path: str | Path) -> Path:
    path = Path(name_or_path)
    if path.suffix != ".pddl":
        path = PDDL_DIR / str(name_or_path) / "domain.pddl"
    if not path.is_file():
        known = sorted(p.parent.name for p in PDDL_DIR.glob("*/domain.pddl"))
        raise DomainError(f"Unknown domain {str(name_or_path)!r} (no file {path}); known: {', '.join(known)}")
    return path


def _parse_error(path: Path, error: Exception) -> DomainError:
    """A DomainError that names the file and, when the parser tells, the line."""
    line = getattr(error, "lineno", None) or getattr(error, "line_number", None)
    where = f"{path}:{line}" if isinstance(line, int) else str(path)
    return DomainError(f"PDDL domain {where}: does not parse: {error}")


def _load_annotations(path: Path, problem: Any) -> dict[str, dict[str, Any]]:
    """Read annotations.yaml beside the domain; check every entry against the actions."""
    file = path.parent / "annotations.yaml"
    entries = yaml.safe_load(file.read_text()) if file.is_file() else {}
    actions = {a.name.lower(): a for a in problem.actions}
    result: dict[str, dict[str, Any]] = {}
    for key, entry in (entries or {}).items():
        action = actions.get(str(key).lower())
        if action is None:
            raise DomainError(f"{file}: annotation for unknown action {key!r}; actions: {', '.join(actions)}")
        params = [p.name for p in action.parameters]
        args = entry.get("args", params)
        unknown = [a for a in args if a not in params]
        if unknown:
            raise DomainError(f"{file}: {key}.args names {unknown}; parameters of {key}: {params}")
        result[action.name] = {"action": entry.get("action", str(key)), "args": args, "say": entry.get("say", "")}
    for name, action in actions.items():
        result.setdefault(name, {"action": name, "args": [p.name for p in action.parameters], "say": ""})
    return result


#: parsed domains by their files' (path, mtime, size): a process - a Ray worker running
#: episode after episode - parses each domain once. Only read: a plan clones the problem
#: before it adds objects (``TaskPlanner._problem``); an edited file is parsed again.
_PARSED: dict[Path, tuple[tuple, Domain]] = {}


def file_key(*paths: Path) -> tuple:
    """What a cache of parsed files is keyed by: each path, its mtime and size (None: absent)."""
    key = []
    for path in paths:
        stat = path.stat() if path.is_file() else None
        key.append((str(path.resolve()), stat and stat.st_mtime_ns, stat and stat.st_size))
    return tuple(key)


def load_domain(name_or_path: str | Path) -> Domain:
    """Parse a domain by name (``domains/pddl/<name>/domain.pddl``) or by file path (once
    per process while its files are unchanged: ``_PARSED``).

    Raises DomainError naming the file (and line) when it does not parse.
    """
    path = _domain_path(name_or_path)
    key = file_key(path, path.parent / "annotations.yaml")
    cached = _PARSED.get(path)
    if cached is None or cached[0] != key:  # one entry a domain file: an edited one replaces it
        cached = _PARSED[path] = (key, _parse_domain(path))
    return cached[1]


def _parse_domain(path: Path) -> Domain:
    from unified_planning.io import PDDLReader

    _quiet_up()
    try:
        problem = PDDLReader().parse_problem(str(path))
    except Exception as error:  # the reader raises pyparsing and UP errors alike
        raise _parse_error(path, error) from error
    check_domain_names(problem, str(path))
    return Domain(problem.name or path.parent.name, path, problem, _load_annotations(path, problem))


def installed_engines() -> list[str]:
    """Names of the installed UP engines that can be used as one-shot planners."""
    from unified_planning.shortcuts import get_environment

    factory = get_environment().factory
    return [name for name in factory.engines if factory.engine(name).is_oneshot_planner()]


def relevant_part(state: SymbolicState, atoms: list[tuple[str, ...]]) -> SymbolicState:
    """The state restricted to the items a plan can need; the rest only inflates grounding.

    Needed: items named in the goal, the held item (it must be put down first), the item
    the base stands close to (where every move starts from), and,
    transitively, the objects in the way of a needed item. In these domains no other
    item's fact appears in a precondition a needed action can reach, so dropping them
    keeps every plan (and makes 300-item shelves plan as fast as 3-item ones).
    """
    items = {n for n, t in state.objects.items() if t == "item"}
    needed = {a for atom in atoms for a in atom[1:] if a in items}
    needed |= {f[1] for f in state.facts if f[0] == "holding"}
    needed |= {f[2] for f in state.facts if f[0] == "robot_at" and f[2] in items}  # the base stands close to it
    in_way = [(f[1], f[2]) for f in state.facts if f[0] == "next_in_way"]
    in_way += [(f[1], f[3]) for f in state.facts if f[0] == "then_in_way"] + [(f[2], f[3]) for f in state.facts if f[0] == "then_in_way"]
    changed = True
    while changed:
        grown = needed | {blocker for blocker, target in in_way if target in needed}
        changed, needed = grown != needed, grown
    keep = {n for n, t in state.objects.items() if t != "item"} | needed
    return SymbolicState(
        {n: t for n, t in state.objects.items() if n in keep},
        {f for f in state.facts if all(a in keep for a in f[1:])},
        {n: c for n, c in state.classes.items() if n in keep},
    )


class TaskPlanner:
    """Plans for goals over a SymbolicState with one PDDL domain and one UP engine.

    Parameters: ``domain`` name or path; ``engine`` a UP one-shot planner name
    (BackendError lists the installed ones); ``time_limit`` seconds per call; ``prune``
    plans over the relevant part of the state only (``relevant_part``).
    """

    def __init__(
        self, domain: str | Path = "fulfillment", *, engine: str = "fast-downward", time_limit: float = 10.0, prune: bool = True
    ):
        engines = installed_engines()
        if engine not in engines:
            raise BackendError(f"Unknown task planner engine {engine!r}; installed: {', '.join(engines)}")
        self.engine = engine
        self.time_limit = float(time_limit)
        self.prune = prune
        self.domain = load_domain(domain)

    def plan(self, state: SymbolicState, goal: str) -> Plan:
        """Plan from ``state`` to ``goal``; an already true goal gives an empty plan.

        Raises DomainError for bad names/goals, PlanNotFound (with ``status``) when the
        engine finds no plan within the time limit.
        """
        started = time.perf_counter()
        for name in state.objects:  # every name, even those pruned away below
            check_name(name, "object name")
        atoms = parse_goal(goal, self.domain, state.objects)
        conflict = contradiction(atoms, self.domain)
        if conflict:  # the relaxed domain would find a plan and run it: refuse before any action
            raise PlanNotFound(f"No plan for {goal}: contradictory goal: {conflict}", status="UNSOLVABLE",
                               why=f"contradictory goal: {conflict}")
        if all(atom in state.facts for atom in atoms):
            return Plan([], self.engine, time.perf_counter() - started, "GOAL_ALREADY_TRUE")
        if self.prune:
            state = relevant_part(state, atoms)
        problem = self._problem(state, atoms)
        result = self._solve(problem)
        status = result.status.name
        if status not in _SOLVED or result.plan is None:
            raise PlanNotFound(f"No plan for {goal} with {self.engine}: {status}", status=status)
        actions = merge_moves([self._action(ai) for ai in result.plan.actions], self.domain)
        return Plan(actions, self.engine, time.perf_counter() - started, status)

    def _solve(self, problem: Any) -> Any:
        import warnings

        from unified_planning.shortcuts import OneshotPlanner

        # Fast Downward's translator writes output.sas into the working directory: two
        # planners running in one folder (two processes, or CI beside a shell) would read
        # each other's tasks. Each call therefore plans in a private folder.
        with _PLANNING_LOCK, tempfile.TemporaryDirectory(prefix="knowplan-plan-") as folder, contextlib.chdir(folder):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # engines warn when they ignore the timeout
                with OneshotPlanner(name=self.engine) as planner:
                    planner.error_on_failed_checks = False
                    return planner.solve(problem, timeout=self.time_limit)

    def _problem(self, state: SymbolicState, atoms: list[tuple[str, ...]]) -> Any:
        """The UP problem: domain + typed objects + true facts + goal atoms.

        Each object is the symbol ``to_symbol(id)``; ``objects`` maps the ids to them, so
        facts and goal atoms (over ids) are grounded without renaming them.
        """
        from unified_planning.model import Object

        problem = self.domain.problem.clone()
        problem.name = "knowplan_problem"
        types = {t.name: t for t in problem.user_types}
        objects = {}
        for name, type_name in sorted(state.objects.items()):
            if type_name not in types:
                raise DomainError(f"Object {name!r} has type {type_name!r}; domain {self.domain.name} types: {', '.join(types)}")
            objects[name] = Object(to_symbol(check_name(name, "object name")), types[type_name])
        problem.add_objects(objects.values())
        predicates = {f.name: f for f in problem.fluents}
        for fact in sorted(state.facts):
            if fact[0] not in predicates:
                continue  # the state speaks of more than this domain does (e.g. clear_into)
            problem.set_initial_value(self._ground(fact, predicates, objects), True)
        for atom in atoms:
            problem.add_goal(self._ground(atom, predicates, objects))
        return problem

    def _ground(self, fact: tuple[str, ...], predicates: dict[str, Any], objects: dict[str, Any]) -> Any:
        fluent = predicates.get(fact[0])
        if fluent is None:
            raise DomainError(f"Fact {fact}: unknown predicate {fact[0]!r}; known: {', '.join(sorted(predicates))}")
        missing = [a for a in fact[1:] if a not in objects]
        if missing or len(fact) - 1 != fluent.arity:
            raise DomainError(f"Fact {fact}: expected {fluent.arity} known objects, unknown: {missing}")
        return fluent(*(objects[a] for a in fact[1:]))

    def _action(self, instance: Any) -> Action:
        """A UP action instance -> executive Action over the scene ids, with its annotation sentence."""
        action = instance.action
        values = {p.name: from_symbol(v.object().name) for p, v in zip(action.parameters, instance.actual_parameters)}
        return annotated(self.domain, action.name, values)


def annotated(domain: Domain, name: str, values: dict[str, str]) -> Action:
    """The executive Action of PDDL action ``name`` with parameter ``values``, annotated."""
    note = domain.annotations[name]
    args = tuple(values[a] for a in note["args"])
    return Action(note["action"], args, note["say"].format(**values))


def merge_moves(actions: list[Action], domain: Domain) -> list[Action]:
    """Fold consecutive base moves ``MoveBase(r, a, b), MoveBase(r, b, c)`` into ``MoveBase(r, a, c)``.

    Why: satisficing engines (Fast Downward's lama-first) sometimes route the base through
    a third place. In these domains MoveBase needs only ``(robot_at r from)``,
    ``(can_approach to)`` and ``(approach_open to)`` and changes nothing else, so the folded
    plan reaches the same state;
    a move back to where the base already stood is dropped.
    """
    move = next((a for a in domain.problem.actions if a.name.lower() == "movebase"), None)
    if move is None or [p.name for p in move.parameters] != ["r", "from", "to"] \
            or domain.annotations[move.name]["args"] != ["r", "from", "to"]:
        return actions
    name = domain.annotations[move.name]["action"]
    merged: list[Action] = []
    for action in actions:
        last = merged[-1] if merged else None
        if action.name == name and last is not None and last.name == name \
                and last.args[0] == action.args[0] and last.args[2] == action.args[1]:
            merged.pop()
            robot, start, goal = last.args[0], last.args[1], action.args[2]
            if start != goal:
                merged.append(annotated(domain, move.name, {"r": robot, "from": start, "to": goal}))
            continue
        merged.append(action)
    return merged


def plan_names(plan: Plan | Iterable[Action]) -> list[str]:
    """Action names of a plan, handy for comparing with the paper's figures."""
    actions = plan.actions if isinstance(plan, Plan) else plan
    return [a.name for a in actions]
