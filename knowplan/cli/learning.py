"""``knowplan learn`` and ``knowplan do``: learned tasks from demonstrations (seed 003).

    knowplan learn NAME --demo BEFORE AFTER [--demo BEFORE AFTER ...] [--min-support K]
                   [--recognisers a,b,...] [--rules FILE]
    knowplan do NAME SCENE [--rules FILE] [--seed N]

``learn`` prints the rules after each demonstration (the paper's Figure 8, as it happens),
then the task in words, and saves it (``--rules FILE``, else
``$KNOWPLAN_LEARNED_DIR/NAME.json``, else ``$XDG_DATA_HOME/knowplan/learned/NAME.json``).
``do`` grounds the saved task in SCENE, plans and executes its goal and looks again; it
exits 0 only if the learned rules hold afterwards.
"""

from __future__ import annotations

import argparse
import re

from core.errors import OptionError, shown
from knowplan.cli.arguments import seed_argument

NAME = re.compile(r"[a-z][a-z0-9_]*\Z")


def add_learning_parsers(subparsers) -> None:
    learn = subparsers.add_parser("learn", help="learn a task from before/after demonstration scenes")
    learn.add_argument("name", help="the task's name (snake_case), e.g. stack")
    learn.add_argument("--demo", nargs=2, action="append", required=True, metavar=("BEFORE", "AFTER"),
                       help="a demonstration: the scene before and after (repeatable)")
    learn.add_argument("--min-support", default=None, help="keep rules found in at least K demonstrations")
    learn.add_argument("--recognisers", default=None, help="comma-separated recogniser names (default: all)")
    learn.add_argument("--rules", default=None, help="where to save the learned task (JSON)")
    learn.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    learn.set_defaults(handler=_run_learn)
    do = subparsers.add_parser("do", help="do a learned task in a scene, checked by looking again")
    do.add_argument("name")
    do.add_argument("scene")
    do.add_argument("--rules", default=None, help="the learned task's file (default: where learn saved it)")
    do.add_argument("--seed", default="0", help="an integer in 0..2**32-1")
    do.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    do.set_defaults(handler=_run_do)


def _name(value: str) -> str:
    if not NAME.fullmatch(value):
        raise OptionError(f"task name: expected snake_case (e.g. stack), got {shown(value)}")
    return value


def _min_support(value):
    if value is None:
        return None
    if not str(value).isdigit() or int(value) < 1:
        raise OptionError(f"--min-support: expected a positive integer, got {shown(value)}")
    return int(value)


def _run_learn(arguments) -> int:
    from learn import LearnedTask
    from perception import Recognisers
    from knowplan.learning import learn_from_scenes, save_task

    name, support = _name(arguments.name), _min_support(arguments.min_support)
    recognisers = Recognisers.named(arguments.recognisers.split(",")) if arguments.recognisers else None

    def show(index: int, task: LearnedTask, observation) -> None:
        print(f"after demonstration {index}: {len(task.rules)} rule(s)")
        for rule in task.rules:
            print("  " + " ".join(rule.as_row()))

    task = learn_from_scenes(name, arguments.demo, min_support=support, recognisers=recognisers, on_demo=show)
    for line in task.explain():
        print(line)
    path = task.save(arguments.rules) if arguments.rules else save_task(task)
    print(f"saved {path}")
    return 0


def _run_do(arguments) -> int:
    from learn import load
    from knowplan.engine import Engine
    from knowplan.learning import find_task

    name = _name(arguments.name)
    task = load(arguments.rules) if arguments.rules else find_task(name)
    with Engine(arguments.scene, seed=seed_argument(arguments.seed)) as engine:
        report = engine.do(task)
    print(f"{name}: goal {report.goal}, roles " + ", ".join(f"{r}={i}" for r, i in sorted(report.roles.items())))
    print(f"execution: {report.execution.status} {report.execution.message}".rstrip())
    for rule, held in report.rules_held.items():
        print(f"  {rule}: {'holds' if held else 'does not hold'}")
    print("done: the learned rules hold" if report.success else "not done")
    return 0 if report.success else 1
