"""Nested-set invariants of the TAB under random teach / move / delete sequences (hypothesis),
checked against a plain Python tree kept alongside, on a real SQLite file."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tab.bank import TestActionBank
from core.errors import TabInputError

CATEGORIES = ("move", "pass", "feed", "support")
OPERATIONS = st.lists(st.tuples(st.sampled_from(["teach", "teach", "move", "bad_move", "delete"]),
                                st.sampled_from(CATEGORIES), st.integers(0, 10**6), st.integers(0, 10**6)),
                      min_size=1, max_size=14)


class PlainForest:
    """The same trees as ordered children lists, keyed by task index."""

    def __init__(self, bank: TestActionBank):
        self.children: dict[str, list[str]] = {}
        self.parent: dict[str, str | None] = {}
        self.name: dict[str, str] = {}
        self.category: dict[str, str] = {}
        stack: list[tuple[str, int]] = []
        for task in bank.tasks():  # preorder: the parent of a task is the last shallower one
            while stack and stack[-1][1] >= task.depth:
                stack.pop()
            self._add(task.idx, task.name, task.category, stack[-1][0] if stack else None)
            stack.append((task.idx, task.depth))

    def _add(self, idx, name, category, parent):
        self.children[idx], self.parent[idx], self.name[idx], self.category[idx] = [], parent, name, category
        if parent is not None:
            self.children[parent].append(idx)

    def tree(self, category: str) -> list[str]:
        return [idx for idx, owner in self.category.items() if owner == category]

    def subtree(self, idx: str) -> list[str]:
        return [idx] + [below for child in self.children[idx] for below in self.subtree(child)]

    def path(self, idx: str) -> list[str]:
        names = []
        while idx is not None:
            names.append(self.name[idx])
            idx = self.parent[idx]
        return names[::-1]

    def preorder(self, category: str) -> list[str]:
        (root,) = [idx for idx in self.tree(category) if self.parent[idx] is None]
        return self.subtree(root)

    def teach(self, idx, name, parent):
        self._add(idx, name, self.category[parent], parent)

    def move(self, idx, new_parent):
        self.children[self.parent[idx]].remove(idx)
        self.children[new_parent].append(idx)
        self.parent[idx] = new_parent

    def delete(self, idx):
        self.children[self.parent[idx]].remove(idx)
        for gone in self.subtree(idx):
            for table in (self.children, self.parent, self.name, self.category):
                del table[gone]


def apply(bank: TestActionBank, plain: PlainForest, operation: tuple, counter: list[int]) -> None:
    kind, category, first, second = operation
    tasks = plain.tree(category)
    pick = tasks[first % len(tasks)]
    if kind == "teach":
        counter[0] += 1
        name = f"taught {counter[0]}"
        taught = bank.teach(name, pick, clues=[f"word{counter[0]}"])
        plain.teach(taught.idx, name, pick)
        return
    movable = [idx for idx in tasks if plain.parent[idx] is not None]
    if not movable:
        return
    moved = movable[first % len(movable)]
    if kind == "delete":
        assert bank.delete(moved) == len(plain.subtree(moved))
        plain.delete(moved)
    elif kind == "move":
        outside = [idx for idx in tasks if idx not in plain.subtree(moved)]
        target = outside[second % len(outside)]
        bank.move(moved, target)
        plain.move(moved, target)
    else:  # under itself or a descendant: refused, nothing changes
        inside = plain.subtree(moved)
        try:
            bank.move(moved, inside[second % len(inside)])
        except TabInputError as error:
            assert "inside the moved subtree" in str(error)
        else:
            raise AssertionError(f"moving {moved} under its own subtree was accepted")


def check_invariants(bank: TestActionBank, plain: PlainForest) -> None:
    tasks = bank.tasks()
    assert sorted(t.idx for t in tasks) == sorted(plain.name)
    for category in CATEGORIES:
        tree = [t for t in tasks if t.category == category]
        by_idx = {t.idx: t for t in tree}
        assert all(t.lft < t.rgt for t in tree)
        assert sorted(b for t in tree for b in (t.lft, t.rgt)) == list(range(1, 2 * len(tree) + 1))
        assert [t.idx for t in tree] == plain.preorder(category)  # listed by lft = the plain preorder
        for task in tree:
            parent = plain.parent[task.idx]
            assert (task.rgt - task.lft + 1) // 2 == len(plain.subtree(task.idx))
            assert task.depth == len(plain.path(task.idx)) - 1
            if parent is not None:
                assert by_idx[parent].lft < task.lft and task.rgt < by_idx[parent].rgt


@settings(derandomize=True, max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(OPERATIONS)
def test_random_teach_move_delete_keep_the_nested_sets_consistent(operations):
    with tempfile.TemporaryDirectory() as folder, TestActionBank(Path(folder) / "tab.sqlite", init=True) as bank:
        plain, counter = PlainForest(bank), [0]
        for operation in operations:
            apply(bank, plain, operation, counter)
            check_invariants(bank, plain)
        for idx in plain.name:  # Figure 4.19's query and retrieval's per-level probes give the plain path
            assert bank.path(idx) == plain.path(idx)
        for idx, name in plain.name.items():
            if name.startswith("taught "):
                found = bank.retrieve(plain.category[idx], [f"word{name.split()[1]}"])
                assert (found.task_idx, list(found.path)) == (idx, plain.path(idx))
