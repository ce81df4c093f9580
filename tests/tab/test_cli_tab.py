"""``knowplan tab teach/list/path/retrieve`` through ``knowplan.cli.main`` on temporary databases."""

from __future__ import annotations

import subprocess
import sys

import pytest

from core.errors import TabDatabaseMissing
from core.paths import REPO_ROOT
from knowplan.cli import main
from knowplan.tab_database import default_database, open_default_bank


@pytest.fixture
def db(tmp_path, monkeypatch):
    monkeypatch.delenv("KNOWPLAN_TAB_DB", raising=False)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))  # never the real home
    path = tmp_path / "tab.sqlite"
    assert main(["tab", "list", "--db", str(path), "--init"]) == 0
    return str(path)


def run(capsys, *argv) -> tuple[int, str, str]:
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_list_prints_the_trees_indented(db, capsys):
    code, out, _ = run(capsys, "tab", "list", "--db", db, "--category", "pass")
    lines = out.splitlines()
    assert code == 0 and lines[0] == "pass:"
    assert lines[1].startswith("  2.2.1 Pass an object  (test actions: Take up, Take back, Put down, Release)")
    assert "          2.2.20 hamburger  (clues: hamburger, burger)" in lines
    assert len(lines) == 23


def test_path_prints_figure_4_19(db, capsys):
    code, out, _ = run(capsys, "tab", "path", "pizza", "--category", "pass", "--db", db)
    assert code == 0
    assert out.splitlines() == ["Pass an object", "  food", "    dishes", "      Hot food", "        pizza"]


def test_teach_then_path_and_retrieve(db, capsys):
    code, out, _ = run(capsys, "tab", "teach", "tiramisu", "--parent", "Not hot food", "--clue", "tiramisu",
                       "--test-action", "Take back", "--db", db)
    assert code == 0
    assert out.strip() == "taught 2.2.23 tiramisu (pass): Pass an object > food > dishes > Not hot food > tiramisu"
    code, out, _ = run(capsys, "tab", "retrieve", "pass", "tiramisu", "--db", db)
    assert code == 0 and "test actions (from tiramisu): Take back" in out
    code, out, _ = run(capsys, "tab", "retrieve", "pass", "hamburger", "--db", db)
    assert "test actions (from Hot food): Take up, Take back, Put down, Release" in out


def test_injection_text_is_a_name_like_any_other(db, capsys):
    name = "'); DROP TABLE tasks; --"
    assert run(capsys, "tab", "teach", name, "--parent", "fruit", "--db", db)[0] == 0
    code, out, _ = run(capsys, "tab", "path", name, "--db", db)
    assert code == 0 and out.splitlines()[-1] == f"    {name}"
    assert run(capsys, "tab", "list", "--db", db)[1].count("\n") == 51 + 4  # tasks and category headers


@pytest.mark.parametrize(("argv", "words"), [
    (["tab", "path", "pizza"], "AmbiguousTask: task 'pizza': several tasks have that name"),
    (["tab", "path", "nowhere"], "TaskNotFound: task 'nowhere'"),
    (["tab", "teach", "x", "--parent", "food", "--test-action", "Fly"], "TaskNotFound: test action 'Fly'"),
    (["tab", "teach", "", "--parent", "food"], "TabInputError: name: expected a non-empty text"),
    (["tab", "teach", "tea", "--parent", "drink"], "already in that tree"),
    (["tab", "retrieve", "fly", "tea"], "TabInputError: category 'fly'"),
])
def test_bad_input_is_one_line_and_exit_2(db, capsys, argv, words):
    code, out, err = run(capsys, *argv, "--db", db)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and words in err


def test_a_corrupt_or_missing_file_is_named_and_init_recreates_it(tmp_path, capsys):
    notes = tmp_path / "notes.sqlite"
    notes.write_text("not a database\n" * 100)
    code, _, err = run(capsys, "tab", "list", "--db", str(notes))
    assert code == 2 and f"TabDatabaseCorrupt: TAB database {notes}:" in err and "--init" in err
    code, _, err = run(capsys, "tab", "path", "tea", "--db", str(tmp_path / "absent.sqlite"))
    assert code == 2 and "TabDatabaseMissing" in err and "absent.sqlite" in err
    assert not (tmp_path / "absent.sqlite").exists()
    code, out, _ = run(capsys, "tab", "path", "tea", "--db", str(notes), "--init")
    assert code == 0 and out.splitlines()[-1] == "      tea"


def test_the_default_database_is_seeded_on_first_use_and_the_variable_names_another(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("KNOWPLAN_TAB_DB", raising=False)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))
    assert default_database() == tmp_path / "data" / "knowplan" / "tab.sqlite"
    code, out, _ = run(capsys, "tab", "path", "salad")
    assert code == 0 and out.splitlines()[-1] == "        salad" and default_database().is_file()
    assert run(capsys, "tab", "teach", "scone", "--parent", "packed")[0] == 0
    assert run(capsys, "tab", "path", "scone")[0] == 0  # the same file: not seeded again
    monkeypatch.setenv("KNOWPLAN_TAB_DB", str(tmp_path / "named.sqlite"))
    code, _, err = run(capsys, "tab", "list")
    assert code == 2 and "named.sqlite: no such file" in err  # a named file is created only with --init


def test_the_library_finds_the_default_bank_by_the_same_rule_without_its_cli(tmp_path, monkeypatch):
    monkeypatch.delenv("KNOWPLAN_TAB_DB", raising=False)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))
    with open_default_bank() as bank:  # what Engine.command opens when given no bank
        assert bank.path("salad")[-1] == "salad" and default_database().is_file()
    monkeypatch.setenv("KNOWPLAN_TAB_DB", str(tmp_path / "named.sqlite"))
    with pytest.raises(TabDatabaseMissing, match="named.sqlite: no such file"):
        open_default_bank()
    loaded = subprocess.run([sys.executable, "-c", "import sys, knowplan.commands, knowplan.engine, knowplan.tab_database; "
                             "print(sorted(m for m in sys.modules if m.startswith('knowplan.cli')))"],
                            cwd=REPO_ROOT, capture_output=True, text=True, timeout=120, check=True)
    assert loaded.stdout.strip() == "[]", "the library imports no module of its command line"
