"""The thesis's TAB (``tab/data/tab_seed.yaml``) into a fresh database.

The trees are given as nested children; lft/rgt are computed here by the modified preorder
tree traversal (thesis section 4.2.2) and must equal the values the file copies from Figures
4.14-4.17, so a mistyped tree is refused instead of seeded.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import yaml
from sqlalchemy.orm import Session

from tab.bank.checks import check_clues, check_text, name_key, phrase_words
from tab.bank.schema import SCHEMA_VERSION, ClueWord, Meta, Task, TaskCategory, TaskClue, TaskTestAction, TestAction
from core.errors import TabDatabaseError

SEED_FILE = Path(str(resources.files("tab") / "data" / "tab_seed.yaml"))


def load_seed(path: Path = SEED_FILE) -> dict:
    with open(path, encoding="utf-8") as handle:
        return yaml.safe_load(handle)


def preorder(tree: dict, *, depth: int = 0, counter: list[int] | None = None) -> list[dict]:
    """The nodes of a nested tree with their computed lft, rgt and depth, in preorder."""
    counter = counter if counter is not None else [0]
    counter[0] += 1
    entry = {**tree, "lft": counter[0], "depth": depth, "given": (tree.get("lft"), tree.get("rgt"))}
    nodes = [entry]
    for child in tree.get("children", []):
        nodes.extend(preorder(child, depth=depth + 1, counter=counter))
    counter[0] += 1
    entry["rgt"] = counter[0]
    return nodes


def seed(session: Session, path: Path = SEED_FILE) -> None:
    """Fill an empty TAB with the categories, trees, clues and test actions of ``path``."""
    data = load_seed(path)
    session.add(Meta(key="schema_version", value=SCHEMA_VERSION))
    task_ids: dict[str, int] = {}
    for category in data["categories"]:
        tree = data["trees"][category["verb"]]
        nodes = preorder(tree)
        numbers = [int(str(node["idx"]).rsplit(".", 1)[1]) for node in nodes]
        session.add(TaskCategory(id=category["id"], name=category["name"], verb=category["verb"],
                                 index_prefix=str(category["index_prefix"]), next_task_number=max(numbers) + 1))
        session.flush()  # the tasks refer to it
        for node in nodes:
            if node["given"] != (node["lft"], node["rgt"]):
                raise TabDatabaseError(f"{path}: task {node['idx']} {node['name']!r}: the file gives lft/rgt "
                                       f"{node['given']}, the tree's nesting gives ({node['lft']}, {node['rgt']})")
            task = Task(idx=str(node["idx"]), name=check_text(node["name"], f"{path}: {node['idx']}.name"),
                        name_key=name_key(node["name"]), category_id=category["id"],
                        lft=node["lft"], rgt=node["rgt"], depth=node["depth"])
            session.add(task)
            session.flush()
            task_ids[task.idx] = task.id
            add_clues(session, task.id, check_clues(node.get("clues", []), f"{path}: {node['idx']}.clues"))
    for action in data["test_actions"]:
        session.add(TestAction(id=action["id"], name=action["name"], intention=action["intention"],
                               action=action["action"]))
        session.flush()
        for idx in action["tasks"]:
            if str(idx) not in task_ids:
                raise TabDatabaseError(f"{path}: test action {action['name']!r} serves unknown task {idx}")
            session.add(TaskTestAction(task_id=task_ids[str(idx)], test_action_id=action["id"]))


def add_clues(session: Session, task_id: int, phrases: tuple[str, ...]) -> None:
    """Store a task's clue phrases and their words (the indexed lookup table)."""
    for phrase in phrases:
        words = phrase_words(phrase)
        clue = TaskClue(task_id=task_id, phrase=phrase, word_count=len(words))
        session.add(clue)
        session.flush()
        session.add_all(ClueWord(clue_id=clue.id, word=word) for word in words)
