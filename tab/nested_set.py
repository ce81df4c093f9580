"""The nested set model (thesis section 4.2.2) on the ``tasks`` table, one tree per category.

Every function runs inside the caller's transaction and keeps the invariants: in a tree of
n nodes the boundaries lft/rgt are the distinct numbers 1..2n, lft < rgt, a parent's interval
contains its children's, a subtree has (rgt - lft + 1) / 2 nodes, and ``depth`` counts the
proper ancestors. Shifts are single UPDATE statements over an index range, never a Python
loop over rows; all values are bound parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

from sqlalchemy import and_, delete, select, update
from sqlalchemy.orm import Session, aliased

from tab.bank.schema import ClueWord, Task, TaskClue, TaskTestAction


@dataclass(frozen=True)
class Node:
    """Where a task sits in its tree."""

    id: int
    category_id: int
    lft: int
    rgt: int
    depth: int

    @property
    def width(self) -> int:
        return self.rgt - self.lft + 1


def node(session: Session, task_id: int) -> Node:
    row = session.execute(select(Task.id, Task.category_id, Task.lft, Task.rgt, Task.depth)
                          .where(Task.id == task_id)).one()
    return Node(*row)


def _shift(session: Session, category_id: int, *, from_value: int, by: int, upto: int | None = None) -> None:
    """Add ``by`` to every lft and every rgt of the tree that is >= ``from_value`` (and <= ``upto``)."""
    for column in (Task.lft, Task.rgt):
        condition = and_(Task.category_id == category_id, column >= from_value)
        if upto is not None:
            condition = and_(condition, column <= upto)
        session.execute(update(Task).where(condition).values({column: column + by})
                        .execution_options(synchronize_session=False))


def open_gap(session: Session, parent: Node, width: int) -> int:
    """Make room for ``width`` boundaries as the parent's last child; returns the new lft."""
    _shift(session, parent.category_id, from_value=parent.rgt, by=width)
    return parent.rgt


def path_rows(session: Session, task_id: int) -> list[tuple[int, str, int]]:
    """(id, name, depth) from the root down to the task: Figure 4.19's Command2, one SELECT.

    ``SELECT parent.name FROM tree AS parent, tree AS node WHERE node.lft BETWEEN parent.lft
    AND parent.rgt AND node.id = :task ORDER BY parent.lft``.
    """
    parent, child = aliased(Task), aliased(Task)
    query = (select(parent.id, parent.name, parent.depth)
             .join(child, and_(child.category_id == parent.category_id,
                               child.lft.between(parent.lft, parent.rgt)))
             .where(child.id == task_id)
             .order_by(parent.lft))
    return [tuple(row) for row in session.execute(query)]


def move_subtree(session: Session, moved: Node, new_parent: Node) -> None:
    """Move the subtree of ``moved`` to be the last child of ``new_parent`` (same tree; the caller
    has refused a parent inside the subtree). The subtree is parked at negative boundaries
    while the gap it leaves closes and the gap it needs opens, then brought back."""
    category, width = moved.category_id, moved.width
    inside = and_(Task.category_id == category, Task.lft >= moved.lft, Task.rgt <= moved.rgt)
    session.execute(update(Task).where(inside).values(lft=-Task.lft, rgt=-Task.rgt)
                    .execution_options(synchronize_session=False))
    _shift(session, category, from_value=moved.rgt + 1, by=-width)
    target = new_parent.rgt - width if new_parent.rgt > moved.rgt else new_parent.rgt
    _shift(session, category, from_value=target, by=width)
    offset, depth_change = target - moved.lft, new_parent.depth + 1 - moved.depth
    parked = and_(Task.category_id == category, Task.lft < 0)
    session.execute(update(Task).where(parked)
                    .values(lft=-Task.lft + offset, rgt=-Task.rgt + offset, depth=Task.depth + depth_change)
                    .execution_options(synchronize_session=False))


def delete_subtree(session: Session, doomed: Node) -> int:
    """Delete the subtree with its clues and test-action links, close the gap; returns its size."""
    inside = and_(Task.category_id == doomed.category_id, Task.lft >= doomed.lft, Task.rgt <= doomed.rgt)
    task_ids = select(Task.id).where(inside)
    clue_ids = select(TaskClue.id).where(TaskClue.task_id.in_(task_ids))
    session.execute(delete(ClueWord).where(ClueWord.clue_id.in_(clue_ids)).execution_options(synchronize_session=False))
    session.execute(delete(TaskClue).where(TaskClue.task_id.in_(task_ids)).execution_options(synchronize_session=False))
    session.execute(delete(TaskTestAction).where(TaskTestAction.task_id.in_(task_ids))
                    .execution_options(synchronize_session=False))
    removed = session.execute(delete(Task).where(inside).execution_options(synchronize_session=False)).rowcount
    _shift(session, doomed.category_id, from_value=doomed.rgt + 1, by=-doomed.width)
    return removed
