"""A learned task: its name, rules, how it was learned; explained in words, saved as JSON.

``save`` / ``load`` write and read one JSON file; ``load`` raises ``RuleFileError`` naming
the file and the field for a missing file, text that is not JSON, or a field of the wrong
kind, so a corrupt file never reaches the planner.
"""

from __future__ import annotations

import json
import re
from dataclasses import asdict, dataclass, field
from pathlib import Path

from core.errors import RuleFileError, shown
from learn.task import ROLES, Rule

FORMAT = "knowplan-learned-task/1"
NAME = re.compile(r"[a-z][a-z0-9_]*")


@dataclass
class LearnedTask:
    """``rules`` hold after the task is done; ``history``: the rules after each demonstration."""

    name: str
    rules: list[Rule]
    demonstrations: int = 0
    min_support: int | None = None
    history: list = field(default_factory=list)
    support: dict = field(default_factory=dict)
    recognisers: list = field(default_factory=list)
    why: str = ""
    seconds: dict = field(default_factory=dict)
    #: each demonstration's scene graphs as learned from: {"demonstration", "moved", "before",
    #: "after"}, the graphs as node-link JSON (``learn.scene.SceneGraph.to_json``), for the page
    scenes: list = field(default_factory=list)

    def explain(self) -> list[str]:
        """Each rule in words; an empty task says why it is empty."""
        if not self.rules:
            return [f"{self.name}: no rule ({self.why or 'the demonstrations share no created relation'})"]
        return [rule.explain() for rule in self.rules]

    def features(self, role: str) -> set[str]:
        """The feature types ``role`` must have for the rules to be grounded."""
        return {r.subject_feature for r in self.rules if r.subject_role == role} | \
            {r.object_feature for r in self.rules if r.object_role == role}

    def to_dict(self) -> dict:
        data = asdict(self)
        data["rules"] = [rule.as_row() for rule in self.rules]
        return {"format": FORMAT, **data}

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.write_text(json.dumps(self.to_dict(), indent=1))
        return path


def load(path: str | Path) -> LearnedTask:
    """The task in ``path``; ``RuleFileError`` naming the file and field if it is not one."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except OSError as error:
        raise RuleFileError(f"{path}: cannot read the learned task: {error.strerror or error}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise RuleFileError(f"{path}: not a learned-task file (expected JSON): {error}") from None
    return from_dict(data, source=str(path))


def from_dict(data, *, source: str = "<memory>") -> LearnedTask:
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise RuleFileError(f"{source}: format: expected {FORMAT!r}, got "
                            f"{shown(data.get('format') if isinstance(data, dict) else data)}")
    name = data.get("name")
    if not isinstance(name, str) or not NAME.fullmatch(name):
        raise RuleFileError(f"{source}: name: expected a snake_case task name, got {shown(name)}")
    rows = data.get("rules")
    if not isinstance(rows, list):
        raise RuleFileError(f"{source}: rules: expected a list of rules, got {shown(rows)}")
    rules = [_rule(row, f"{source}: rules[{n}]") for n, row in enumerate(rows)]
    demos = data.get("demonstrations", 0)
    if not isinstance(demos, int) or isinstance(demos, bool) or demos < 0:
        raise RuleFileError(f"{source}: demonstrations: expected a count, got {shown(demos)}")
    support = data.get("min_support")
    if support is not None and (not isinstance(support, int) or isinstance(support, bool) or support < 1):
        raise RuleFileError(f"{source}: min_support: expected a positive integer or null, got {shown(support)}")
    history = data.get("history", [])
    if not isinstance(history, list):
        raise RuleFileError(f"{source}: history: expected a list, got {shown(history)}")
    return LearnedTask(name, rules, demos, support, history, dict(data.get("support") or {}),
                       list(data.get("recognisers") or []), str(data.get("why", "")), dict(data.get("seconds") or {}),
                       _scenes(data.get("scenes", []), source))


def _scenes(scenes, source: str) -> list:
    """The demonstrations' scene graphs of a task file (none in files written before them)."""
    if not isinstance(scenes, list):
        raise RuleFileError(f"{source}: scenes: expected a list, got {shown(scenes)}")
    for n, scene in enumerate(scenes):
        graphs = [scene.get(side) for side in ("before", "after")] if isinstance(scene, dict) else [None]
        if not all(isinstance(g, dict) and isinstance(g.get("nodes"), list) and isinstance(g.get("links"), list)
                   for g in graphs):
            raise RuleFileError(f"{source}: scenes[{n}]: expected {{demonstration, moved, before, after}} with "
                                f"node-link graphs (nodes and links lists), got {shown(scene)}")
    return scenes


def _rule(row, where: str) -> Rule:
    if not isinstance(row, list) or len(row) != 5 or not all(isinstance(v, str) and NAME.fullmatch(v) for v in row):
        raise RuleFileError(f"{where}: expected [role, feature, relation, role, feature] of snake_case names, "
                            f"got {shown(row)}")
    if row[0] not in ROLES or row[3] not in ROLES:
        raise RuleFileError(f"{where}: roles must be {' or '.join(ROLES)}, got {row[0]!r} and {row[3]!r}")
    return Rule(*row)
