"""The queries of backward retrieval (thesis section 4.3): locate the task, then walk up.

Both are index probes, not scans, so retrieval costs about the same at 10 or 100,000 tasks:
the clue lookup goes through ``clue_words(word)``; the path is found level by level through
``tasks(category_id, depth, lft)`` (the ancestor at depth d is the task of depth d with the
largest lft <= the task's lft, since the intervals of one level are disjoint and ordered),
which gives the rows of Figure 4.19's query without its range scan over lft. The statements
are built once with bound parameters (building a SQLAlchemy statement costs more than
running it here).
"""

from __future__ import annotations

from functools import lru_cache

from sqlalchemy import Connection, bindparam, func, literal, select, union_all

from tab.bank.schema import ClueWord, Task, TaskClue, TaskTestAction, TestAction

MATCHES = (select(TaskClue.task_id, TaskClue.phrase, Task.depth, Task.lft)
           .join(ClueWord, ClueWord.clue_id == TaskClue.id)
           .join(Task, Task.id == TaskClue.task_id)
           .where(ClueWord.word.in_(bindparam("words", expanding=True)), Task.category_id == bindparam("category"))
           .group_by(TaskClue.id, TaskClue.task_id, TaskClue.phrase, TaskClue.word_count, Task.depth, Task.lft)
           .having(func.count(ClueWord.word) == TaskClue.word_count))
ROOT = select(Task.id, Task.depth, Task.lft).where(Task.category_id == bindparam("category"), Task.lft == 1)
ACTIONS = (select(TaskTestAction.task_id, TestAction.id, TestAction.name, TestAction.intention, TestAction.action)
           .join(TestAction, TestAction.id == TaskTestAction.test_action_id)
           .where(TaskTestAction.task_id.in_(bindparam("tasks", expanding=True)))
           .order_by(TestAction.id))


def best_match(connection: Connection, category_id: int, words: frozenset[str]) -> tuple[tuple, tuple[str, ...]] | None:
    """((task id, depth, lft), matched clue phrases) of the most specific task whose clues match
    ``words``: deepest first, then more command words covered, then smallest lft; None if none."""
    if not words:
        return None
    candidates: dict[tuple, set[str]] = {}
    for task_id, phrase, depth, lft in connection.execute(MATCHES, {"words": sorted(words), "category": category_id}):
        candidates.setdefault((task_id, depth, lft), set()).add(phrase)
    if not candidates:
        return None

    def rank(item):
        (_task_id, depth, lft), phrases = item
        covered = {word for phrase in phrases for word in phrase.split()}
        return (-depth, -len(covered), lft)

    task, phrases = min(candidates.items(), key=rank)
    return task, tuple(sorted(phrases))


def root(connection: Connection, category_id: int) -> tuple:
    return tuple(connection.execute(ROOT, {"category": category_id}).one())


@lru_cache(maxsize=256)
def _ancestors_statement(depth: int):
    """One SELECT: a UNION ALL of one index probe per level 0..depth."""
    levels = [select(Task.id, Task.name, Task.idx, literal(level).label("level"))
              .where(Task.category_id == bindparam("category"), Task.depth == level, Task.lft <= bindparam("lft"))
              .order_by(Task.lft.desc()).limit(1).subquery().select()
              for level in range(depth + 1)]
    return union_all(*levels) if len(levels) > 1 else levels[0]


def ancestor_rows(connection: Connection, category_id: int, depth: int, lft: int) -> list[tuple[int, str, str]]:
    """(id, name, idx) from the root down to the task at (depth, lft) of the category's tree."""
    rows = connection.execute(_ancestors_statement(depth), {"category": category_id, "lft": lft}).all()
    return [(row[0], row[1], row[2]) for row in sorted(rows, key=lambda row: row[3])]


def path_with_actions(connection: Connection, category_id: int, task: tuple) -> tuple[list, str | None, list[tuple]]:
    """The path to ``task`` (id, depth, lft), the name of the nearest task on it that has test
    actions, and those actions as (id, name, intention, action)."""
    _task_id, depth, lft = task
    path = ancestor_rows(connection, category_id, depth, lft)
    by_task: dict[int, list[tuple]] = {}
    for owner_id, *action in connection.execute(ACTIONS, {"tasks": [row[0] for row in path]}):
        by_task.setdefault(owner_id, []).append(tuple(action))
    for owner_id, name, _idx in reversed(path):
        if owner_id in by_task:
            return path, name, by_task[owner_id]
    return path, None, []
