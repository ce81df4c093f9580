"""``knowplan tab``: manage the taught tasks of the Test Action Bank.

    knowplan tab teach NAME --parent P [--category C] [--clue W ...] [--test-action A ...] [--db FILE] [--init]
    knowplan tab list [--category C] [--db FILE] [--init]
    knowplan tab path NAME [--category C] [--db FILE] [--init]
    knowplan tab retrieve CATEGORY CLUE ... [--db FILE] [--init]

The database is ``--db FILE`` (a path or a SQLAlchemy URL), else ``$KNOWPLAN_TAB_DB``, else
``$XDG_DATA_HOME/knowplan/tab.sqlite`` (``~/.local/share/knowplan/tab.sqlite``), by the rule of
``knowplan.tab_database`` that ``Engine.command`` uses too. The default file is created and
seeded with the thesis's TAB on first use, when it is absent; a file named by ``--db`` or
``$KNOWPLAN_TAB_DB`` must exist unless ``--init`` is given. ``--init`` recreates the database
(its taught tasks are lost). A missing or corrupt file is one error line, exit 2.
"""

from __future__ import annotations

import argparse

from knowplan.tab_database import DB_VARIABLE, default_database, open_default_bank


def add_tab_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``tab`` and its commands on the ``knowplan`` parser's subparsers."""
    tab = subparsers.add_parser("tab", help="manage the taught tasks of the Test Action Bank")
    commands = tab.add_subparsers(dest="tab_command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--db", help=f"database file or SQLAlchemy URL (default ${DB_VARIABLE}, "
                                     f"else {default_database()})")
    common.add_argument("--init", action="store_true", help="recreate the database with the thesis's TAB")
    common.add_argument("--category", help="pass, move, feed or support: where a name is in several trees")
    common.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)

    teach = commands.add_parser("teach", parents=[common], help="add a taught task under a parent task")
    teach.add_argument("name")
    teach.add_argument("--parent", required=True, help="the parent task's name or index (e.g. 2.2.15)")
    teach.add_argument("--clue", action="append", default=[], help="a clue word or phrase (repeatable)")
    teach.add_argument("--test-action", action="append", default=[], dest="test_actions",
                       help="the name of a test action of the bank (repeatable)")
    teach.set_defaults(handler=_run_teach)

    listing = commands.add_parser("list", parents=[common], help="print the task trees, indented")
    listing.set_defaults(handler=_run_list)

    path = commands.add_parser("path", parents=[common], help="print the path from the root to a task")
    path.add_argument("name")
    path.set_defaults(handler=_run_path)

    retrieve = commands.add_parser("retrieve", parents=[common], help="backward retrieval of test actions")
    retrieve.add_argument("retrieve_category", metavar="CATEGORY")
    retrieve.add_argument("clues", nargs="+", metavar="CLUE")
    retrieve.set_defaults(handler=_run_retrieve)
    return tab


def open_bank(arguments):
    """The bank of ``--db`` / ``$KNOWPLAN_TAB_DB`` / the default file (seeded when absent)."""
    return open_default_bank(arguments.db, init=arguments.init)


def _run_teach(arguments) -> int:
    with open_bank(arguments) as bank:
        task = bank.teach(arguments.name, arguments.parent, clues=arguments.clue,
                          test_actions=arguments.test_actions, category=arguments.category)
        print(f"taught {task.idx} {task.name} ({task.category}): {' > '.join(bank.path(task.idx))}")
    return 0


def _run_list(arguments) -> int:
    with open_bank(arguments) as bank:
        for task in bank.tasks(arguments.category):
            if task.depth == 0:
                print(f"{task.category}:")
            extras = [f"clues: {', '.join(task.clues)}"] if task.clues else []
            extras += [f"test actions: {', '.join(task.test_actions)}"] if task.test_actions else []
            suffix = f"  ({'; '.join(extras)})" if extras else ""
            print(f"{'  ' * (task.depth + 1)}{task.idx} {task.name}{suffix}")
    return 0


def _run_path(arguments) -> int:
    with open_bank(arguments) as bank:
        for depth, name in enumerate(bank.path(arguments.name, category=arguments.category)):
            print(f"{'  ' * depth}{name}")
    return 0


def _run_retrieve(arguments) -> int:
    with open_bank(arguments) as bank:
        found = bank.retrieve(arguments.retrieve_category, arguments.clues)
    print(f"task: {found.task_idx} {found.task}" + ("" if found.matched_clues else " (no clue matched: the root)"))
    print(f"path: {' > '.join(found.path)}")
    print(f"test actions (from {found.actions_from or 'no task'}): {', '.join(found.test_actions) or 'none'}")
    return 0
