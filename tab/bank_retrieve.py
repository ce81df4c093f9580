"""The two queries of backward retrieval (thesis section 4.3): locate, then walk up.

Both are index probes, not scans, so retrieval costs the same at 10 or 100,000 tasks:
the clue lookup goes through ``clue_words(word)``; the path is found level by level
through ``tasks(category_id, depth, lft)`` (the ancestor at depth d is the task of depth d
with the largest lft <= the task's lft, since the intervals of one level are disjoint and
ordered), which gives the same rows as Figure 4.19's query without its range scan.
"""

from __future__ import annotations

from sqlalchemy import func, literal, select, union_all
from sqlalchemy.orm import Session

from tab.bank_schema import ClueWord, Task, TaskClue, TaskTestAction, TestAction


def best_match(session: Session, category_id: int, words: frozenset[str]) -> tuple[int, tuple[str, ...]] | None:
    """(task id, matched clue phrases) of the most specific task whose clues match ``words``:
    deepest first, then more command words covered, then smallest lft; None if none matches."""
    if not words:
        return None
    matched_words = func.count(ClueWord.word)
    query = (select(TaskClue.task_id, TaskClue.phrase, TaskClue.word_count, Task.depth, Task.lft)
             .join(ClueWord, ClueWord.clue_id == TaskClue.id)
             .join(Task, Task.id == TaskClue.task_id)
             .where(ClueWord.word.in_(sorted(words)), Task.category_id == category_id)
             .group_by(TaskClue.id, TaskClue.task_id, TaskClue.phrase, TaskClue.word_count, Task.depth, Task.lft)
             .having(matched_words == TaskClue.word_count))
    candidates: dict[int, dict] = {}
    for task_id, phrase, _count, depth, lft in session.execute(query):
        entry = candidates.setdefault(task_id, {"depth": depth, "lft": lft, "phrases": set()})
        entry["phrases"].add(phrase)
    if not candidates:
        return None

    def rank(item):
        task_id, entry = item
        covered = {word for phrase in entry["phrases"] for word in phrase.split()}
        return (-entry["depth"], -len(covered), entry["lft"])

    task_id, entry = min(candidates.items(), key=rank)
    return task_id, tuple(sorted(entry["phrases"]))


def ancestor_rows(session: Session, task: Task) -> list[tuple[int, str, str]]:
    """(id, name, idx) from the root down to ``task``: one SELECT, one index probe per level."""
    levels = [select(Task.id, Task.name, Task.idx, literal(depth).label("level"))
              .where(Task.category_id == task.category_id, Task.depth == depth, Task.lft <= task.lft)
              .order_by(Task.lft.desc()).limit(1).subquery().select()
              for depth in range(task.depth + 1)]
    query = union_all(*levels) if len(levels) > 1 else levels[0]
    rows = sorted(session.execute(query), key=lambda row: row[3])
    return [(row[0], row[1], row[2]) for row in rows]


def path_with_actions(session: Session, task_id: int) -> tuple[list[tuple[int, str, str]], str | None, list[TestAction]]:
    """The path to the task, the name of the nearest task on it with test actions, and those actions."""
    task = session.get(Task, task_id)
    path = ancestor_rows(session, task)
    ids = [row[0] for row in path]
    links = session.execute(select(TaskTestAction.task_id, TestAction).join(TestAction)
                            .where(TaskTestAction.task_id.in_(ids)).order_by(TestAction.id)).all()
    by_task: dict[int, list[TestAction]] = {}
    for owner_id, action in links:
        by_task.setdefault(owner_id, []).append(action)
    for owner_id, name, _idx in reversed(path):
        if owner_id in by_task:
            return path, name, by_task[owner_id]
    return path, None, []
