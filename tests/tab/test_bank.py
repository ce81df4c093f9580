"""The Test Action Bank on a real SQLite file: the thesis's trees, test actions and retrievals
(the Test Action Bank thesis, chapter 4), taught tasks, bad input, injection text and corrupt files."""

from __future__ import annotations

import hashlib
import sqlite3

import pytest
from sqlalchemy import create_engine, inspect, text

from tab.bank import TestActionBank
from core.errors import (AmbiguousTask, TabDatabaseCorrupt, TabDatabaseError, TabDatabaseMissing, TabInputError,
                           TaskNotFound)

# Figures 4.14-4.17 as printed: index, name, lft, rgt.
FIGURE_TREES = {
    "pass": [("2.2.1", "Pass an object", 1, 44), ("2.2.2", "drink", 2, 15), ("2.2.3", "food", 16, 37),
             ("2.2.4", "fruit", 38, 43), ("2.2.5", "Hot drink", 3, 8), ("2.2.6", "Not hot drink", 9, 14),
             ("2.2.7", "dishes", 17, 30), ("2.2.8", "packed", 31, 36), ("2.2.9", "apple", 39, 40),
             ("2.2.10", "banana", 41, 42), ("2.2.11", "coffee", 4, 5), ("2.2.12", "tea", 6, 7),
             ("2.2.13", "beer", 10, 11), ("2.2.14", "water", 12, 13), ("2.2.15", "Hot food", 18, 23),
             ("2.2.16", "Not hot food", 24, 29), ("2.2.17", "Muffin", 32, 33), ("2.2.18", "bread", 34, 35),
             ("2.2.19", "pizza", 19, 20), ("2.2.20", "hamburger", 21, 22), ("2.2.21", "salad", 25, 26),
             ("2.2.22", "ketchup", 27, 28)],
    "support": [("2.1.1", "support by arm", 1, 26), ("2.1.2", "sit/stand", 2, 7), ("2.1.3", "walk", 8, 25),
                ("2.1.4", "sit down", 3, 4), ("2.1.5", "Stand up", 5, 6), ("2.1.6", "On the stairs", 9, 14),
                ("2.1.7", "On the same level", 15, 24), ("2.1.8", "upstairs", 10, 11),
                ("2.1.9", "downstairs", 12, 13), ("2.1.10", "Left", 16, 17), ("2.1.11", "Right", 18, 19),
                ("2.1.12", "Forward", 20, 21), ("2.1.13", "Backward", 22, 23)],
    "feed": [("2.4.1", "Feed user", 1, 14), ("2.4.2", "Solid food", 2, 7), ("2.4.3", "Liquid", 8, 13),
             ("2.4.4", "Pizza", 3, 4), ("2.4.5", "Rice", 5, 6), ("2.4.6", "Water", 9, 10), ("2.4.7", "soup", 11, 12)],
    "move": [("2.3.1", "Move an object", 1, 16), ("2.3.2", "Keep balance", 2, 7),
             ("2.3.3", "Needn't keep balance", 8, 15), ("2.3.4", "A bucket of water", 3, 4), ("2.3.5", "fridge", 5, 6),
             ("2.3.6", "TV", 9, 10), ("2.3.7", "Bed", 11, 12), ("2.3.8", "table", 13, 14)],
}
WALK, STAIRS, SIT = ["2.1.1", "2.1.3", "2.1.7"], ["2.1.1", "2.1.3", "2.1.6"], ["2.1.1", "2.1.2"]
MOVE_ALL = ["2.3.1", "2.3.2", "2.3.3"]
HANDS_OVER = ["2.2.1", "2.2.4", "2.2.5", "2.2.6", "2.2.8", "2.2.15", "2.2.16"]
# Figure 4.18: test action -> the task indices (TaskIdx) it serves.
FIGURE_4_18 = {
    "Walk forward": WALK, "Walk backward": WALK, "Turn right": WALK, "Turn left": WALK,
    "Walk upstairs": STAIRS, "Walk downstairs": STAIRS, "Support stand up": SIT, "Support sit down": SIT,
    "Take up": ["2.2.1", "2.2.5", "2.2.15"], "Take back": ["2.2.1", "2.2.5", "2.2.6", "2.2.15", "2.2.16"],
    "Put down": HANDS_OVER, "Release": HANDS_OVER, "Move up": ["2.3.3"], "Move down": ["2.3.3"],
    "Move left": MOVE_ALL, "Move right": MOVE_ALL, "Move forward": MOVE_ALL, "Move backward": MOVE_ALL,
    "Stay still": MOVE_ALL, "Move near user's mouth": ["2.4.1"],
}
TABLES = {"tab_meta", "task_categories", "tasks", "task_clues", "clue_words", "test_actions", "task_test_actions"}
INJECTION = "'); DROP TABLE tasks; --"


@pytest.fixture(scope="module")
def thesis_bank(tmp_path_factory):
    """The thesis's TAB, only read by the tests that use it."""
    return TestActionBank(tmp_path_factory.mktemp("tab") / "thesis.sqlite", init=True)


@pytest.fixture(params=["file", "url"])
def fresh_bank(request, tmp_path):
    """A TAB to change, on a file path and on a SQLAlchemy URL (the same checks on both)."""
    path = tmp_path / "tab.sqlite"
    bank = TestActionBank(path if request.param == "file" else f"sqlite:///{path}", init=True)
    yield bank
    bank.close()


@pytest.fixture(scope="module")
def refused_bank(tmp_path_factory):
    """A TAB that only refused operations touch: each test checks that it stays unchanged."""
    path = tmp_path_factory.mktemp("refused") / "tab.sqlite"
    with TestActionBank(path, init=True) as bank:
        yield bank, path


def row_counts(path) -> dict[str, int]:
    with sqlite3.connect(path) as connection:
        return {table: connection.execute(f"SELECT count(*) FROM {table}").fetchone()[0] for table in sorted(TABLES)}


@pytest.mark.parametrize("category", sorted(FIGURE_TREES))
def test_the_four_trees_reproduce_figures_4_14_to_4_17(thesis_bank, category):
    tasks = thesis_bank.tasks(category)
    assert sorted((t.idx, t.name, t.lft, t.rgt) for t in tasks) == sorted(FIGURE_TREES[category])
    assert [t.depth for t in tasks if t.lft == 1] == [0]


def test_the_category_table_is_figure_4_13(tmp_path):
    path = tmp_path / "tab.sqlite"
    TestActionBank(path, init=True).close()
    with sqlite3.connect(path) as connection:
        rows = connection.execute("SELECT id, name, verb FROM task_categories ORDER BY id").fetchall()
    assert rows == [(1, "move object", "move"), (2, "pass object", "pass"), (3, "feed food", "feed"),
                    (4, "support by arm", "support")]


def test_the_test_action_table_is_figure_4_18(thesis_bank):
    actions = thesis_bank.test_actions()
    assert [a.name for a in actions] == list(FIGURE_4_18)
    assert [a.id for a in actions] == list(range(1, 21))  # the figure numbers its rows 1..20
    served: dict[str, list[str]] = {name: [] for name in FIGURE_4_18}
    for task in thesis_bank.tasks():
        for name in task.test_actions:
            served[name].append(task.idx)
    assert {name: sorted(idx) for name, idx in served.items()} == {n: sorted(i) for n, i in FIGURE_4_18.items()}
    assert actions[8].intention == "Hold firmly" and actions[11].intention == "Ready to hold"


def test_the_path_of_give_me_some_pizza_is_figure_4_19(thesis_bank):
    assert thesis_bank.path("pizza", category="pass") == ["Pass an object", "food", "dishes", "Hot food", "pizza"]
    assert thesis_bank.path("2.2.19") == thesis_bank.path("pizza", category="pass")
    assert thesis_bank.path("Pizza", category="feed") == ["Feed user", "Solid food", "Pizza"]


def test_please_give_me_a_hamburger_retrieves_the_four_test_actions_of_figure_4_22(thesis_bank):
    found = thesis_bank.retrieve("pass", ["hamburger"])
    assert found.test_actions == ("Take up", "Take back", "Put down", "Release")
    assert found.path == ("Pass an object", "food", "dishes", "Hot food", "hamburger")
    assert (found.task, found.task_idx, found.actions_from, found.matched_clues) == \
        ("hamburger", "2.2.20", "Hot food", ("hamburger",))
    assert [d.intention for d in found.details] == ["Hold firmly", "Hold firmly", "Ready to hold", "Ready to hold"]


def test_pizza_and_salad_differ_as_in_figure_4_23(thesis_bank):
    assert thesis_bank.retrieve("pass", ["pizza"]).test_actions == ("Take up", "Take back", "Put down", "Release")
    salad = thesis_bank.retrieve("pass", ["salad"])
    assert salad.path == ("Pass an object", "food", "dishes", "Not hot food", "salad")
    assert salad.test_actions == ("Take back", "Put down", "Release")


@pytest.mark.parametrize(("category", "clues", "task", "actions_from"), [
    ("pass", ["cup", "tea"], "tea", "Hot drink"),  # section 4.3.2: tea belongs to "hot drink"
    ("pass", ["drink"], "drink", "Pass an object"),  # one word of "hot drink" does not reach it
    ("pass", ["hot", "drink"], "Hot drink", "Hot drink"),
    ("pass", ["not", "hot", "drink"], "Not hot drink", "Not hot drink"),  # equal depth: more words covered
    ("pass", ["apple"], "apple", "fruit"),
    ("pass", ["food", "pizza"], "pizza", "Hot food"),  # the deepest match wins
    ("feed", ["soup"], "soup", "Feed user"),
    ("move", ["bucket", "water"], "A bucket of water", "Keep balance"),
    ("move", ["tv"], "TV", "Needn't keep balance"),
    ("support", ["upstairs"], "upstairs", "On the stairs"),
    ("support", ["left"], "Left", "On the same level"),
    ("support", ["up"], "Stand up", "sit/stand"),
])
def test_backward_retrieval_walks_up_to_the_nearest_task_with_test_actions(thesis_bank, category, clues, task,
                                                                           actions_from):
    found = thesis_bank.retrieve(category, clues)
    assert (found.task, found.actions_from) == (task, actions_from)
    assert found.test_actions and found.path[-1] == task


def test_no_matching_clue_starts_at_the_root_and_says_so(thesis_bank):
    found = thesis_bank.retrieve("pass", ["spaceship"])
    assert (found.task, found.path, found.matched_clues) == ("Pass an object", ("Pass an object",), ())
    assert found.test_actions == ("Take up", "Take back", "Put down", "Release")
    assert thesis_bank.retrieve("Pass Object", []).task == "Pass an object"  # the category's name works too


def test_ties_at_equal_depth_go_to_the_leftmost_task(fresh_bank):
    fresh_bank.teach("espresso", "Hot drink", clues=["shot"], category="pass")
    fresh_bank.teach("vodka", "Not hot drink", clues=["shot"], category="pass")
    assert fresh_bank.retrieve("pass", ["shot"]).task == "espresso"
    fresh_bank.move("vodka", "Hot drink", category="pass")  # now right of espresso, still at depth 3
    fresh_bank.move("espresso", "Not hot drink", category="pass")
    assert fresh_bank.retrieve("pass", ["shot"]).task == "vodka"


def test_a_taught_task_is_found_by_its_clues_and_uses_its_own_test_actions(fresh_bank):
    taught = fresh_bank.teach("tiramisu", "Not hot food", clues=["tiramisu", "Italian Dessert"],
                              test_actions=["take back"], category="pass")
    assert (taught.idx, taught.depth, taught.clues, taught.test_actions) == \
        ("2.2.23", 4, ("tiramisu", "italian dessert"), ("Take back",))
    assert fresh_bank.retrieve("pass", ["dessert", "italian"]).test_actions == ("Take back",)
    assert fresh_bank.retrieve("pass", ["dessert"]).task == "Pass an object"  # half a clue does not match
    cake = fresh_bank.teach("cake", "tiramisu", clues=["cake"])
    assert cake.idx == "2.2.24"
    assert fresh_bank.retrieve("pass", ["cake"]).actions_from == "tiramisu"


def test_move_and_delete_keep_the_trees_consistent(fresh_bank):
    fresh_bank.move("Hot food", "packed", category="pass")
    assert fresh_bank.path("hamburger") == ["Pass an object", "food", "packed", "Hot food", "hamburger"]
    assert fresh_bank.retrieve("pass", ["hamburger"]).actions_from == "Hot food"
    assert fresh_bank.delete("food", category="pass") == 11  # food is 16..37
    pass_tree = fresh_bank.tasks("pass")
    assert len(pass_tree) == 11 and sorted(b for t in pass_tree for b in (t.lft, t.rgt)) == list(range(1, 23))
    with pytest.raises(TaskNotFound, match="'salad'"):
        fresh_bank.path("salad")
    assert fresh_bank.retrieve("pass", ["pizza"]).task == "Pass an object"  # feed's Pizza is another tree
    assert fresh_bank.path("Pizza") == ["Feed user", "Solid food", "Pizza"]  # no longer ambiguous


@pytest.mark.parametrize(("operation", "error", "words"), [
    (lambda b: b.move("dishes", "pizza", category="pass"), TabInputError, "inside the moved subtree"),
    (lambda b: b.move("dishes", "dishes", category="pass"), TabInputError, "inside the moved subtree"),
    (lambda b: b.move("Pass an object", "fruit"), TabInputError, "root"),
    (lambda b: b.move("soup", "drink"), TaskNotFound, "'drink'"),  # another tree: not found in soup's
    (lambda b: b.move("soup", "drink", category="pass"), TaskNotFound, "'soup'"),
    (lambda b: b.delete("Feed user"), TabInputError, "root"),
    (lambda b: b.delete("pizza"), AmbiguousTask, "2.2.19 'pizza' \\(pass\\), 2.4.4 'Pizza' \\(feed\\)"),
    (lambda b: b.teach("Tea", "drink"), TabInputError, "already in that tree"),
    (lambda b: b.teach("x", "nowhere"), TaskNotFound, "'nowhere'"),
    (lambda b: b.teach("x", "drink", test_actions=["Fly"]), TaskNotFound, "'Fly'.*expected one of: Walk forward"),
    (lambda b: b.teach("", "drink"), TabInputError, "name: expected a non-empty text"),
    (lambda b: b.teach("   ", "drink"), TabInputError, "non-empty"),
    (lambda b: b.teach("x" * 201, "drink"), TabInputError, "at most 200 characters, got 201"),
    (lambda b: b.teach("two\nlines", "drink"), TabInputError, "printable"),
    (lambda b: b.teach("bell\x07", "drink"), TabInputError, "printable"),
    (lambda b: b.teach(42, "drink"), TabInputError, "expected a text, got int"),
    (lambda b: b.teach("x", "drink", clues="tea"), TabInputError, "a list of clues, got the text 'tea'"),
    (lambda b: b.teach("x", "drink", clues=[""]), TabInputError, r"clues\[0\]: expected a non-empty text"),
    (lambda b: b.teach("x", "drink", clues=["a" * 300]), TabInputError, r"clues\[0\]: expected at most 200"),
    (lambda b: b.teach("x", "drink", category="fly"), TabInputError, "expected one of: move, pass, feed, support"),
    (lambda b: b.retrieve("fly", ["tea"]), TabInputError, "category 'fly'"),
    (lambda b: b.teach_tree("drink", ["lemonade"]), TabInputError, "taught task: expected"),
    (lambda b: b.teach_tree("drink", [{"name": "a"}, {"name": "A"}]), TabInputError, "unique in a tree"),
    (lambda b: b.retrieve("pass", ["tea\x00"]), TabInputError, "printable"),
])
def test_bad_input_gets_a_named_error_and_changes_nothing(refused_bank, operation, error, words):
    bank, path = refused_bank
    before = row_counts(path)
    with pytest.raises(error, match=words):
        operation(bank)
    assert row_counts(path) == before


def test_sql_text_in_names_and_clues_is_stored_verbatim_and_the_tables_survive(fresh_bank, tmp_path):
    clue = "x'); delete from clue_words; --"
    taught = fresh_bank.teach(INJECTION, "Not hot food", clues=[clue], category="pass")
    assert taught.name == INJECTION
    assert fresh_bank.path(INJECTION) == ["Pass an object", "food", "dishes", "Not hot food", INJECTION]
    assert fresh_bank.retrieve("pass", clue.split()).task == INJECTION
    assert fresh_bank.retrieve("pass", [INJECTION]).task == "Pass an object"
    fresh_bank.teach("Robert'); DROP TABLE test_actions;--", INJECTION)
    fresh_bank.move(INJECTION, "packed", category="pass")
    assert fresh_bank.delete(INJECTION, category="pass") == 2
    with sqlite3.connect(tmp_path / "tab.sqlite") as connection:
        names = {row[0] for row in connection.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    assert TABLES <= names
    assert row_counts(tmp_path / "tab.sqlite")["tasks"] == 50 and len(fresh_bank.test_actions()) == 20


def test_reading_never_writes(tmp_path):
    path = tmp_path / "tab.sqlite"
    TestActionBank(path, init=True).close()
    before = (path.stat().st_mtime_ns, hashlib.sha256(path.read_bytes()).hexdigest(), row_counts(path))
    with TestActionBank(path) as bank:
        bank.retrieve("pass", ["hamburger"])
        bank.retrieve("move", ["nothing"])
        bank.path("salad")
        bank.task("2.2.5")
        bank.tasks()
        bank.test_actions()
        with pytest.raises(TaskNotFound):
            bank.path(INJECTION)
        with bank._db.read.connect() as connection, pytest.raises(Exception, match="readonly"):
            connection.execute(text("DELETE FROM tasks"))  # the reading connections cannot write
    assert (path.stat().st_mtime_ns, hashlib.sha256(path.read_bytes()).hexdigest(), row_counts(path)) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tab.sqlite"]  # no journal left behind


def _sqlite_with_other_tables(path):
    with sqlite3.connect(path) as connection:
        connection.execute("CREATE TABLE shopping (item TEXT)")


def _old_schema(path):
    TestActionBank(path, init=True).close()
    with sqlite3.connect(path) as connection:
        connection.execute("UPDATE tab_meta SET value = '0'")


def _no_depth_column(path):
    TestActionBank(path, init=True).close()
    with sqlite3.connect(path) as connection:
        connection.execute("DROP INDEX ix_tasks_category_depth_lft")
        connection.execute("ALTER TABLE tasks DROP COLUMN depth")


@pytest.mark.parametrize(("make", "error", "words"), [
    (lambda p: None, TabDatabaseMissing, "no such file"),
    (lambda p: p.write_text("these are my notes, not a database\n" * 40), TabDatabaseCorrupt, "file is not a database"),
    (lambda p: p.write_bytes(b""), TabDatabaseCorrupt, "holds no tables"),
    (_sqlite_with_other_tables, TabDatabaseCorrupt, "holds shopping, lacks clue_words"),
    (_old_schema, TabDatabaseCorrupt, "schema version '0', expected '1'"),
    (_no_depth_column, TabDatabaseCorrupt, "table tasks lacks columns depth"),
    (lambda p: p.mkdir(), TabDatabaseCorrupt, "not a file"),  # --init cannot help here
])
def test_a_missing_or_corrupt_file_is_named_and_init_recreates_it(tmp_path, make, error, words):
    path = tmp_path / "tab.sqlite"
    make(path)
    with pytest.raises(error, match=words) as raised:
        TestActionBank(path)
    assert str(path) in str(raised.value)
    if path.is_dir():
        with pytest.raises(TabDatabaseCorrupt, match="a directory"):
            TestActionBank(path, init=True)
        return
    assert "--init" in str(raised.value)
    with TestActionBank(path, init=True) as bank:
        assert bank.retrieve("pass", ["hamburger"]).actions_from == "Hot food"
    with TestActionBank(path) as bank:
        assert len(bank.tasks()) == 50


def test_any_sqlalchemy_url_works_and_a_bad_one_is_named(tmp_path):
    with TestActionBank("sqlite://", init=True) as bank:  # in memory: one connection for reads and writes
        bank.teach("lemonade", "Not hot drink", category="pass", clues=["lemonade"])
        assert bank.retrieve("pass", ["lemonade"]).actions_from == "Not hot drink"
    with pytest.raises(TabDatabaseError, match="nosuchdialect"):
        TestActionBank("nosuchdialect://host/db")
    with pytest.raises(TabDatabaseMissing, match="absent.sqlite"):
        TestActionBank(f"sqlite:///{tmp_path}/absent.sqlite")


def test_init_on_a_server_url_drops_only_the_tab_tables(tmp_path):
    path = tmp_path / "shared.sqlite"
    engine = create_engine(f"sqlite:///{path}")
    with engine.begin() as connection:
        connection.execute(text("CREATE TABLE orders (id INTEGER)"))
    engine.dispose()
    with TestActionBank(f"sqlite:///{path}", init=True) as bank:  # a file URL: the file is recreated
        assert len(bank.tasks()) == 50
    assert "orders" not in inspect(create_engine(f"sqlite:///{path}")).get_table_names()
