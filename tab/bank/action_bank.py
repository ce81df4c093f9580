"""The Test Action Bank (thesis chapter 4): task trees in the nested set model, test actions,
and backward retrieval of a command's test actions.

    bank = TestActionBank("tab.sqlite", init=True)       # the thesis's four trees, 20 test actions
    bank.path("pizza", category="pass")                  # ['Pass an object', 'food', 'dishes', 'Hot food', 'pizza']
    bank.retrieve("pass", {"hamburger"}).test_actions    # ('Take up', 'Take back', 'Put down', 'Release')
    bank.teach("tiramisu", "Not hot food", clues=["tiramisu"], category="pass")

A task is named by its index (``2.2.19``) or its name (case ignored); a name held by several
trees (``pizza`` is in pass and feed) needs ``category=``. Each write (teach, teach_tree, move,
delete) is one transaction; the reads (path, tasks, retrieve, test_actions) run on read-only
connections and never write.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from sqlalchemy import insert, select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from core.errors import shown
from tab import nested_set
from tab.bank.checks import check_clues, check_text, command_clues, name_key, phrase_words
from tab.bank.db import check_present, check_schema, open_database, recreate
from tab.bank.retrieve import best_match, path_with_actions, root
from tab.bank.schema import ClueWord, Task, TaskCategory, TaskClue, TaskTestAction, TestAction
from tab.bank.seed import SEED_FILE, seed
from tab.bank.records import Retrieval, TaskInfo, TestActionInfo
from core.errors import AmbiguousTask, TabInputError, TaskNotFound

__all__ = ["TestActionBank", "Retrieval", "TaskInfo", "TestActionInfo"]


class TestActionBank:
    """A TAB on a SQLite file (``url_or_path`` a path) or any SQLAlchemy URL.

    Raises ``TabDatabaseMissing`` / ``TabDatabaseCorrupt`` (naming the file) unless ``init``,
    which recreates the database and seeds it from ``seed_file`` (the thesis's TAB).
    """

    __test__ = False  # not a pytest class

    def __init__(self, url_or_path: str | Path, *, init: bool = False, seed_file: Path = SEED_FILE):
        self._db = open_database(url_or_path)
        self._categories: list | None = None  # (id, verb, name) rows; no operation adds categories
        if init:
            recreate(self._db)
            with self._writing() as session:
                seed(session, seed_file)
        else:
            check_present(self._db)
            check_schema(self._db)

    @property
    def location(self) -> str:
        """The file or URL (password hidden) of this bank."""
        return self._db.label

    def close(self) -> None:
        self._db.write.dispose()
        self._db.read.dispose()

    def __enter__(self) -> TestActionBank:
        return self

    def __exit__(self, *_exc) -> None:
        self.close()

    # -- reading -------------------------------------------------------------------------

    def path(self, task: str, *, category: str | None = None) -> list[str]:
        """The names from the root of the task's tree down to the task (Figure 4.19)."""
        with self._reading() as session:
            found = self._task(session, task, category)
            return [name for _id, name, _depth in nested_set.path_rows(session, found.id)]

    def task(self, task: str, *, category: str | None = None) -> TaskInfo:
        """One task (by index or name) with its boundaries, clues and own test actions."""
        with self._reading() as session:
            found = self._task(session, task, category)
            clues = session.scalars(select(TaskClue.phrase).where(TaskClue.task_id == found.id).order_by(TaskClue.id))
            actions = session.scalars(select(TestAction.name).join(TaskTestAction)
                                      .where(TaskTestAction.task_id == found.id).order_by(TestAction.id))
            return TaskInfo(found.idx, found.name, _verb(session, found.category_id), found.lft, found.rgt,
                            found.depth, tuple(clues), tuple(actions))

    def tasks(self, category: str | None = None) -> list[TaskInfo]:
        """Every task in preorder (category by category), with clues and own test actions."""
        with self._reading() as session:
            query = select(Task, TaskCategory.verb).join(TaskCategory).order_by(Task.category_id, Task.lft)
            if category is not None:
                query = query.where(Task.category_id == self._category(session, category).id)
            rows = session.execute(query).all()
            clues, actions = _clues_and_actions(session)
            return [TaskInfo(task.idx, task.name, verb, task.lft, task.rgt, task.depth,
                             tuple(clues.get(task.id, ())), tuple(actions.get(task.id, ()))) for task, verb in rows]

    def test_actions(self) -> list[TestActionInfo]:
        """Figure 4.18's table."""
        with self._reading() as session:
            return [_action_info(action) for action in session.scalars(select(TestAction).order_by(TestAction.id))]

    def retrieve(self, category: str, clues: Iterable[str]) -> Retrieval:
        """Backward retrieval: locate the most specific task of the category's tree whose clues
        match, then go up its path until a task has test actions.

        Most specific = the deepest matching task. Ties go to the task whose matching clues
        cover more of the command's words, then to the leftmost (smallest lft, the first in
        the preorder listing). A clue of several words matches only when all its words are
        among ``clues``. When nothing matches, the search starts at the root.
        """
        words = command_clues(clues)
        with self._db.read.connect() as connection:
            category_id, verb = self._category_row(connection, category)
            match = best_match(connection, category_id, words)
            task, matched = match if match is not None else (root(connection, category_id), ())
            path, owner, actions = path_with_actions(connection, category_id, task)
            connection.rollback()  # a read never commits
        details = tuple(TestActionInfo(*action) for action in actions)
        return Retrieval(category=verb, task=path[-1][1], task_idx=path[-1][2],
                         path=tuple(name for _id, name, _idx in path), test_actions=tuple(a.name for a in details),
                         matched_clues=matched, actions_from=owner, details=details)

    # -- writing -------------------------------------------------------------------------

    def teach(self, name: str, parent: str, *, clues: Iterable[str] = (), test_actions: Iterable[str] = (),
              category: str | None = None) -> TaskInfo:
        """Add a taught task as the last child of ``parent``; returns it with its new index."""
        (index,) = self.teach_tree(parent, [{"name": name, "clues": clues, "test_actions": test_actions}],
                                   category=category)
        return self.task(index)

    def teach_tree(self, parent: str, forest: Sequence[dict], *, category: str | None = None) -> list[str]:
        """Add taught subtrees under ``parent`` in one transaction (one gap opened, rows inserted in
        bulk): each item ``{"name", "clues", "test_actions", "children": [...]}``. Returns the new
        tasks' indices in preorder."""
        nodes = _flatten(forest)
        with self._writing() as session:
            anchor = self._task(session, parent, category)
            top = nested_set.node(session, anchor.id)
            known = _test_action_ids(session, {a for n in nodes for a in n["test_actions"]})
            owner = session.get(TaskCategory, top.category_id)
            lft = nested_set.open_gap(session, top, 2 * len(nodes))
            rows = []
            for number, node in enumerate(nodes, start=owner.next_task_number):
                rows.append({"idx": f"{owner.index_prefix}.{number}", "name": node["name"],
                             "name_key": name_key(node["name"]), "category_id": top.category_id,
                             "lft": lft + node["lft"], "rgt": lft + node["rgt"], "depth": top.depth + 1 + node["depth"]})
            owner.next_task_number += len(nodes)
            ids = session.scalars(insert(Task).returning(Task.id, sort_by_parameter_order=True), rows).all()
            _insert_clues(session, ids, [node["clues"] for node in nodes])
            links = [{"task_id": i, "test_action_id": known[a]} for i, node in zip(ids, nodes) for a in node["test_actions"]]
            if links:
                session.execute(insert(TaskTestAction), links)
        return [row["idx"] for row in rows]

    def move(self, task: str, new_parent: str, *, category: str | None = None) -> None:
        """Make ``task``'s subtree the last child of ``new_parent`` in the same tree."""
        with self._writing() as session:
            moved = self._task(session, task, category)
            target = self._task(session, new_parent, category or _verb(session, moved.category_id))
            if moved.lft == 1:
                raise TabInputError(f"move {shown(task)}: the root of a category's tree cannot move")
            if target.category_id != moved.category_id:
                raise TabInputError(f"move {shown(task)} under {shown(new_parent)}: they are in different trees")
            if moved.lft <= target.lft and target.rgt <= moved.rgt:
                raise TabInputError(f"move {shown(task)} under {shown(new_parent)}: the new parent is inside "
                                    f"the moved subtree; expected a task outside it")
            nested_set.move_subtree(session, nested_set.node(session, moved.id), nested_set.node(session, target.id))

    def delete(self, task: str, *, category: str | None = None) -> int:
        """Delete the task and its descendants; returns how many tasks went."""
        with self._writing() as session:
            doomed = self._task(session, task, category)
            if doomed.lft == 1:
                raise TabInputError(f"delete {shown(task)}: the root of a category's tree cannot be deleted")
            return nested_set.delete_subtree(session, nested_set.node(session, doomed.id))

    # -- helpers -------------------------------------------------------------------------

    @contextmanager
    def _reading(self) -> Iterator[Session]:
        with Session(self._db.read) as session:
            try:
                yield session
            finally:
                session.rollback()  # a read never commits

    @contextmanager
    def _writing(self) -> Iterator[Session]:
        try:
            with Session(self._db.write) as session, session.begin():
                yield session
        except IntegrityError as error:
            raise TabInputError(f"TAB {self.location}: refused ({_constraint(error)})") from None

    def _category_row(self, connection, category: str) -> tuple[int, str]:
        """(id, verb) of a category named by verb or name; the four rows are read once per bank."""
        if self._categories is None:
            self._categories = connection.execute(select(TaskCategory.id, TaskCategory.verb, TaskCategory.name)
                                                  .order_by(TaskCategory.id)).all()
        key = name_key(check_text(category, "category"))
        for category_id, verb, name in self._categories:
            if key in (verb.casefold(), name.casefold()):
                return category_id, verb
        known = ", ".join(verb for _id, verb, _name in self._categories)
        raise TabInputError(f"category {shown(category)}: unknown; expected one of: {known}")

    def _category(self, session: Session, category: str) -> TaskCategory:
        key = name_key(check_text(category, "category"))
        for row in session.scalars(select(TaskCategory).order_by(TaskCategory.id)):
            if key in (row.verb.casefold(), row.name.casefold()):
                return row
        known = ", ".join(session.scalars(select(TaskCategory.verb).order_by(TaskCategory.id)))
        raise TabInputError(f"category {shown(category)}: unknown; expected one of: {known}")

    def _task(self, session: Session, task: str, category: str | None) -> Task:
        """The task of index or name ``task`` (in ``category`` when given)."""
        check_text(task, "task")
        query = select(Task).where((Task.idx == task.strip()) | (Task.name_key == name_key(task)))
        if category is not None:
            query = query.where(Task.category_id == self._category(session, category).id)
        found = session.scalars(query.order_by(Task.category_id, Task.lft)).all()
        by_index = [t for t in found if t.idx == task.strip()]
        found = by_index or found
        where = f" in category {category}" if category else ""
        if not found:
            raise TaskNotFound(f"task {shown(task)}: no task of that name or index{where}; "
                               "`knowplan tab list` shows them")
        if len(found) > 1:
            listed = ", ".join(f"{t.idx} {t.name!r} ({_verb(session, t.category_id)})" for t in found)
            raise AmbiguousTask(f"task {shown(task)}: several tasks have that name: {listed}; "
                                "give the category (--category) or the index")
        return found[0]


def _verb(session: Session, category_id: int) -> str:
    return session.execute(select(TaskCategory.verb).where(TaskCategory.id == category_id)).scalar_one()


def _flatten(forest: Sequence[dict], depth: int = 0, counter: list[int] | None = None) -> list[dict]:
    """Checked nodes of ``forest`` in preorder, with lft/rgt counted from 0 and depth from 0."""
    counter = counter if counter is not None else [-1]
    if isinstance(forest, (str, dict)) or not isinstance(forest, Sequence):
        raise TabInputError(f"taught tasks: expected a list of {{name, clues, children}}, got {shown(forest)}")
    nodes = []
    for item in forest:
        if not isinstance(item, dict):
            raise TabInputError(f"taught task: expected {{name, clues, test_actions, children}}, got {shown(item)}")
        counter[0] += 1
        node = {"name": check_text(item.get("name"), "name"), "clues": check_clues(item.get("clues", ())),
                "test_actions": tuple(check_text(a, "test action") for a in item.get("test_actions", ())),
                "lft": counter[0], "depth": depth}
        nodes.append(node)
        nodes.extend(_flatten(item.get("children", []), depth + 1, counter))
        counter[0] += 1
        node["rgt"] = counter[0]
    if depth == 0:
        seen: set[str] = set()
        for node in nodes:
            if name_key(node["name"]) in seen:
                raise TabInputError(f"taught tasks: names must be unique in a tree, got {shown(node['name'])} twice")
            seen.add(name_key(node["name"]))
    return nodes


def _test_action_ids(session: Session, names: set[str]) -> dict[str, int]:
    known = {action.name.casefold(): action.id for action in session.scalars(select(TestAction))}
    unknown = sorted(name for name in names if name.casefold() not in known)
    if unknown:
        listed = ", ".join(session.scalars(select(TestAction.name).order_by(TestAction.id)))
        raise TaskNotFound(f"test action {shown(unknown[0])}: unknown; expected one of: {listed}")
    return {name: known[name.casefold()] for name in names}


def _insert_clues(session: Session, task_ids: Sequence[int], phrases: Sequence[tuple[str, ...]]) -> None:
    rows = [{"task_id": task_id, "phrase": phrase, "word_count": len(phrase_words(phrase))}
            for task_id, task_phrases in zip(task_ids, phrases) for phrase in task_phrases]
    if not rows:
        return
    clue_ids = session.scalars(insert(TaskClue).returning(TaskClue.id, sort_by_parameter_order=True), rows).all()
    words = [{"clue_id": clue_id, "word": word} for clue_id, row in zip(clue_ids, rows)
             for word in phrase_words(row["phrase"])]
    session.execute(insert(ClueWord), words)


def _clues_and_actions(session: Session) -> tuple[dict[int, list[str]], dict[int, list[str]]]:
    clues: dict[int, list[str]] = {}
    for task_id, phrase in session.execute(select(TaskClue.task_id, TaskClue.phrase).order_by(TaskClue.id)):
        clues.setdefault(task_id, []).append(phrase)
    actions: dict[int, list[str]] = {}
    for task_id, name in session.execute(select(TaskTestAction.task_id, TestAction.name).join(TestAction)
                                         .order_by(TestAction.id)):
        actions.setdefault(task_id, []).append(name)
    return clues, actions


def _action_info(action: TestAction) -> TestActionInfo:
    return TestActionInfo(action.id, action.name, action.intention, action.action)


def _constraint(error: IntegrityError) -> str:
    text = str(error.orig) if error.orig is not None else str(error)
    if "uq_task_name_per_tree" in text or "name_key" in text:
        return "a task of that name is already in that tree; names are unique in a tree"
    return text.splitlines()[0]

