"""Learned tasks in the knowledge base: told facts the KB lists by query.

``remember(kb, task)`` tells ``learned_task(Name)`` and one
``learned_rule(Name, SubjectRole, SubjectFeature, Relation, ObjectRole, ObjectFeature)``
per rule (replacing what was told of ``Name`` before); ``learned_tasks(kb)`` lists the
names, ``recall(kb, name)`` rebuilds the rules. Every name is checked snake_case before it
is told, so no user text reaches Prolog unchecked.
"""

from __future__ import annotations

from core.errors import QueryError, shown
from learn.learned import NAME, LearnedTask
from learn.task import Rule

TASK, RULE = "learned_task", "learned_rule"


def _declare(kb) -> None:
    kb.declare_told(TASK, 1)
    kb.declare_told(RULE, 6)


def remember(kb, task: LearnedTask) -> None:
    if not NAME.fullmatch(task.name):
        raise QueryError(f"learned task name: expected snake_case, got {shown(task.name)}")
    _declare(kb)
    kb.retract(TASK, task.name)
    kb.retract(RULE, task.name, "A", "B", "C", "D", "E")
    kb.tell(TASK, task.name)
    for rule in task.rules:
        kb.tell(RULE, task.name, *rule.as_row())


def learned_tasks(kb) -> list[str]:
    """The names of the tasks the KB has learned, sorted."""
    _declare(kb)
    return sorted(row["Name"] for row in kb.ask(TASK, "Name"))


def recall(kb, name: str) -> list[Rule]:
    """The rules the KB holds for ``name`` (``QueryError`` if it learned no such task)."""
    if name not in learned_tasks(kb):
        raise QueryError(f"no learned task {shown(name)}; known: {', '.join(learned_tasks(kb)) or 'none'}")
    rows = kb.ask(RULE, name, "A", "B", "C", "D", "E")
    return sorted(Rule(r["A"], r["B"], r["C"], r["D"], r["E"]) for r in rows)
