"""What the Test Action Bank returns: frozen dataclasses, no database handles."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TestActionInfo:
    """A row of Figure 4.18: the test action, the user intention it tests, what the robot does."""

    __test__ = False  # not a pytest class
    id: int
    name: str
    intention: str
    action: str


@dataclass(frozen=True)
class TaskInfo:
    """A task of a tree with its nested-set boundaries, clues and own test actions."""

    idx: str
    name: str
    category: str  # the category's verb: pass, move, feed, support
    lft: int
    rgt: int
    depth: int  # 0 at the root
    clues: tuple[str, ...] = ()
    test_actions: tuple[str, ...] = ()


@dataclass(frozen=True)
class Retrieval:
    """Backward retrieval (thesis section 4.3.2) of a command's test actions.

    ``task`` is the located task (the deepest one whose clues match; the category's root when
    none matches, and then ``matched_clues`` is empty), ``path`` its names from the root,
    ``actions_from`` the task on that path, nearest to ``task``, that has test actions, and
    ``test_actions`` their names in the order of Figure 4.18 (empty when no task on the path
    has any).
    """

    category: str
    task: str
    task_idx: str
    path: tuple[str, ...]
    test_actions: tuple[str, ...]
    matched_clues: tuple[str, ...]
    actions_from: str | None = None
    details: tuple[TestActionInfo, ...] = ()
