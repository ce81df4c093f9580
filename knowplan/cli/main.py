"""The `knowplan` command: demo, plan, query, say, bench, backends, tab, serve.

    knowplan demo grocery                 the store service of the paper's scenario
    knowplan plan SCENE GOAL [--planner fast-downward] [--gui] [--report run.jsonl]
    knowplan query SCENE "on_physical(X, display_1)"
    knowplan say SCENE "please bring me a coffee can" [--wants CLASS]   a spoken command
    knowplan bench NAME [--json]
    knowplan backends                     the names each pluggable part accepts
    knowplan train-classifier [SCENE]     re-train the shape classifier (knowplan/cli/train_classifier.py)
    knowplan tab teach/list/path/retrieve taught tasks of the Test Action Bank (knowplan/cli/bank.py)
    knowplan learn NAME --demo BEFORE AFTER [...] / knowplan do NAME SCENE   learned tasks (cli/learning.py)
    knowplan serve [SCENE] [--host 127.0.0.1] [--port 8000] [--seed N] [--token T] [--data DIR] [--mute]
                                          [--hand-over]
    knowplan learn-skill shake SCENE | grid   learn a skill with human advice (knowplan/cli/learn_skill.py)

Exit codes: 0 done; 1 not achieved; 2 bad input or an error that ended the run (one line
``knowplan: DomainError: ...``; a ``--report`` file still ends with its summary record,
status ABORTED; argparse's own usage errors exit 2 too); 3 internal error (an exception
that is not a ``KnowplanError``, i.e. a bug: one line ``knowplan: internal error: ...``);
130 interrupted (status INTERRUPTED). ``--debug`` (before or after the command) prints the
traceback as well. ``plan`` exits 0 when the
requested goal was achieved: restocking the idle robot does afterwards is reported on a
line of its own and does not change the exit code. ``demo`` exits 0 only when the whole
scenario was achieved, restocking included, since restocking is part of what it shows.
"""

from __future__ import annotations

import argparse
import re
import runpy
import sys
import traceback
from pathlib import Path

from core.errors import BackendError, KnowplanError, OptionError, shown
from core.paths import REPO_ROOT
from knowplan.cli.arguments import check_text_arguments, seed_argument
from knowplan.cli.bank import add_tab_parser
from knowplan.cli.train_classifier import add_train_classifier_parser
from knowplan.quiet_import import import_pybullet_quietly

BENCHMARKS_DIR = REPO_ROOT / "benchmarks"
QUERY_PATTERN = re.compile(r"^\s*([a-z][a-zA-Z0-9_]*)\s*(?:\((.*)\))?\s*$")


EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED = 2, 3, 130
BENCHMARK_NAME = re.compile(r"[a-z][a-z0-9_]*\Z")


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    try:
        check_text_arguments(argv)  # an undecodable byte: one line, before argparse or pyswip sees it
    except OptionError as error:
        _explain(f"{type(error).__name__}: {error}", "--debug" in argv)
        return EXIT_BAD_INPUT
    parser = _parser()
    arguments = parser.parse_args(argv)
    if arguments.handler is not _run_serve:  # the web process never loads the physics (its worker child does)
        import_pybullet_quietly()
    debug = getattr(arguments, "debug", False)
    try:
        return arguments.handler(arguments)
    except KnowplanError as error:
        _explain(f"{type(error).__name__}: {error}", debug)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("knowplan: interrupted; the report keeps everything up to here", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as error:  # a bug: one line, the traceback with --debug
        _explain(f"internal error: {type(error).__name__}: {error}" + ("" if debug else " (use --debug for the traceback)"),
                 debug)
        return EXIT_INTERNAL


def _explain(message: str, debug: bool) -> None:
    """One line on stderr (newlines folded, so it stays one), after the traceback with ``--debug``."""
    if debug:
        traceback.print_exc(file=sys.stderr)
    line = " ".join(message.split()) if "\n" in message else message
    print(f"knowplan: {line}", file=sys.stderr)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="knowplan", description="Knowledge-and-planning engine for service robots")
    parser.add_argument("--debug", action="store_true", help="print the traceback of an error too")
    commands = parser.add_subparsers(dest="command", required=True)

    demo = commands.add_parser("demo", help="run the store service scenario of a scene")
    demo.add_argument("scene", nargs="?", default="grocery")
    _add_run_options(demo)
    demo.set_defaults(handler=_run_demo)

    plan = commands.add_parser("plan", help="plan and execute one PDDL goal in a scene")
    plan.add_argument("scene")
    plan.add_argument("goal", help='PDDL goal over KB individuals, e.g. "(on coffee_can_1 counter_1)"')
    _add_run_options(plan)
    plan.set_defaults(handler=_run_plan)

    query = commands.add_parser("query", help="ask the knowledge base, e.g. 'on_physical(X, display_1)'")
    query.add_argument("scene")
    query.add_argument("query")
    query.add_argument("--no-survey", action="store_true", help="do not perceive the furniture first (a-priori knowledge only)")
    query.set_defaults(handler=_run_query)

    from knowplan.cli.say import add_say_parser
    say = add_say_parser(commands, _add_run_options, _engine)

    backends = commands.add_parser("backends", help="list the names each pluggable part accepts")
    backends.set_defaults(handler=_run_backends)

    bench = commands.add_parser("bench", help="run a benchmark script of benchmarks/")
    bench.add_argument("name", help="one of: " + ", ".join(_benchmark_names()))
    bench.add_argument("rest", nargs=argparse.REMAINDER, help="arguments passed to the benchmark (e.g. --json)")
    bench.set_defaults(handler=_run_bench)
    add_tab_parser(commands)  # knowplan tab teach/list/path/retrieve (knowplan/cli/bank.py)
    add_train_classifier_parser(commands)  # knowplan train-classifier (knowplan/cli/train_classifier.py)
    from knowplan.cli.learn_skill import add_learn_skill_parser
    add_learn_skill_parser(commands)  # knowplan learn-skill shake/grid (knowplan/cli/learn_skill.py)
    from knowplan.cli.learning import add_learning_parsers
    add_learning_parsers(commands)  # knowplan learn / do: learned tasks (knowplan/cli/learning.py)
    serve = commands.add_parser("serve", help="the web front end: orders, live plan, knowledge graph, speech")
    serve.add_argument("scene", nargs="?", default="grocery")
    serve.add_argument("--host", default="127.0.0.1", help="bind address; other than loopback needs --token")
    serve.add_argument("--port", default="8000", help="TCP port (0..65535)")
    serve.add_argument("--seed", default="0", help="an integer in 0..2**32-1")
    serve.add_argument("--token", help="every request must send 'Authorization: Bearer TOKEN' (or ?token=)")
    serve.add_argument("--data", default=".knowplan-serve", help="folder of the order queue, reports and speech")
    serve.add_argument("--mute", action="store_true", help="no spoken annotations")
    serve.add_argument("--hand-over", action="store_true",
                       help="a customer takes each served item from the counter (it leaves the world and the KB)")
    serve.add_argument("--restock", action="store_true",
                       help="idle between orders, the robot restocks its displays (an order preempts it)")
    serve.add_argument("--store", help="share the world model through this store: a directory or an http:// "
                                       "SPARQL endpoint (the page then shows every robot in it)")
    serve.set_defaults(handler=_run_serve)
    for command in (demo, plan, query, say, backends, bench, serve):  # --debug after the command works too
        command.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    return parser


def _add_run_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--planner", default="fast-downward", help="unified-planning engine name")
    parser.add_argument("--motion", default="RRTConnect", help="OMPL planner name")
    parser.add_argument("--mode", default="offline", choices=["offline", "online"])
    parser.add_argument("--seed", default="0", help="an integer in 0..2**32-1 (simulator, noise, faults, planners)")
    parser.add_argument("--gui", action="store_true", help="open the PyBullet window")
    parser.add_argument("--report", type=Path, help="write the execution report here (JSON Lines, appended live)")
    parser.add_argument("--snapshots", type=Path, help="save a PNG of the scene after each action into this folder")
    parser.add_argument("--detector", default="oracle",
                        help="perception's detector: oracle (the simulator's segmentation names each detection) "
                             "or svm (the shape classifier names the class, the KB's beliefs the instance)")
    parser.add_argument("--classifier", type=Path, help="the shape-classifier model for --detector svm "
                                                        "(default the shipped one; `knowplan train-classifier`)")


def _engine(arguments, scene: str):
    from knowplan.engine import Engine

    return Engine(
        scene,
        planner=arguments.planner,
        motion=arguments.motion,
        mode=arguments.mode,
        seed=seed_argument(arguments.seed),
        gui=arguments.gui,
        report_path=arguments.report,
        snapshots=arguments.snapshots,
        on_action=_print_progress,
        detector=arguments.detector,
        classifier=arguments.classifier,
    )


def _print_progress(record) -> None:
    mark = "ok " if record.success else "FAIL"
    detail = "" if record.success else f"  <- {record.cause} {' '.join(record.objects)} {record.message}".rstrip()
    print(f"[{record.index:2d}] {mark} {record.annotation or record.action}{detail}", flush=True)


def _run_demo(arguments) -> int:
    from knowplan.scenarios import run_demo

    with _engine(arguments, arguments.scene) as engine:
        report = run_demo(engine, printer=print)
    print(report.summary_text())
    return 0 if report.all_achieved else 1  # the demo shows restocking too: it must work


def _run_plan(arguments) -> int:
    with _engine(arguments, arguments.scene) as engine:
        engine.post_goal(arguments.goal)
        report = engine.run()  # the idle robot may restock afterwards; that is not the requested goal
    print(report.summary_text())
    return 0 if report.success else 1


def _run_query(arguments) -> int:
    from knowplan.engine import Engine

    predicate, args = parse_query(arguments.query)
    with Engine(arguments.scene) as engine:
        if not arguments.no_survey:
            engine.kb.ask(predicate, *args)  # a bad query fails here, before the survey's seconds
            engine.survey()
        answers = engine.kb.ask(predicate, *args)
    if not answers:
        print("false.")
    for answer in answers:
        print(", ".join(f"{name} = {value}" for name, value in answer.items()) or "true.")
    return 0


def _run_backends(arguments) -> int:
    from knowplan.backends import available

    for kind, names in available().items():
        print(f"{kind}: {', '.join(names)}")
    return 0


def _run_serve(arguments) -> int:
    from knowplan.web import serve

    return serve(scene=arguments.scene, host=arguments.host, port=_port(arguments.port), seed=seed_argument(arguments.seed),
                 token=arguments.token, data_dir=arguments.data, mute=arguments.mute, hand_over=arguments.hand_over,
                 restock=arguments.restock,
                 store=arguments.store)


def _port(text: str):
    """``--port`` as an int when it is one (the serve options check the range and name it)."""
    return int(text, 10) if text.isdigit() else text


def parse_query(text: str) -> tuple[str, list[str]]:
    """Split ``pred(a, B)`` into the predicate and its arguments (no Prolog text is built)."""
    match = QUERY_PATTERN.match(text)
    if not match:
        from core.errors import QueryError

        raise QueryError(f"Query {shown(text)}: expected predicate(arg, ...), e.g. on_physical(X, display_1)")
    predicate, inner = match.group(1), match.group(2)
    args = [arg.strip() for arg in inner.split(",")] if inner and inner.strip() else []
    return predicate, args


def _benchmark_names() -> list[str]:
    """The runnable benchmark scripts of benchmarks/ (by name; helpers start with ``_``)."""
    return sorted(path.stem for path in BENCHMARKS_DIR.glob("*.py") if BENCHMARK_NAME.match(path.stem))


def _run_bench(arguments) -> int:
    known = _benchmark_names()
    name = arguments.name
    if not BENCHMARK_NAME.match(name) or name not in known:  # a name, never a path to run
        raise BackendError(f"bench: unknown benchmark {shown(name)}; expected one of: {', '.join(known)}")
    script = BENCHMARKS_DIR / f"{name}.py"
    sys.argv = [str(script), *arguments.rest]
    runpy.run_path(str(script), run_name="__main__")
    return 0


if __name__ == "__main__":
    sys.exit(main())
