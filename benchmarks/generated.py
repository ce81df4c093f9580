"""Orders on generated worlds nobody tuned for: N seeded stores (or tabletops).

Each world comes from ``sim.generate`` with its orders' ground truth (situation,
achievable, cause). Every order runs in a fresh ``Engine(scene, seed=world_seed)`` as
``(on <item> <home>)`` with ``run(until_idle=False)``, and is timed (wall seconds). An
achievable order succeeds when the report says so; an unachievable one is "clean" when
it did not succeed and the report names the right cause (``right_cause``).

    .venv/bin/python benchmarks/generated.py [--worlds 100] [--seed 0] [--tabletop] [--json]
        [--ray auto|HOST:PORT] [--cpus N] [--out FILE.jsonl | --resume FILE.jsonl]

A world is one episode of ``knowplan.episodes``: ``--ray auto`` runs worlds as Ray tasks
on every core; results are ordered by world, so the output (the digest included) is the
same wherever they ran.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import statistics
import sys
import time
import traceback

from evaluation import displacement
from knowplan.engine import Engine
from knowplan.episodes import add_runner_arguments, main_of, report_crashed, run_episodes, runner_options
from sim.generate import CAUSES, SITUATIONS, generate_store, generate_tabletop

#: words a report's goal reason or failure message uses for each cause
CAUSE_WORDS = {"NO_GRASP": ("no_grasp", "too wide", "no side grasp fits", "does not fit the opening"),
               "OUT_OF_REACH": ("out_of_reach", "reach")}


def right_cause(situation: str, report) -> bool:
    """Whether an unachievable order's report names its cause: a failure with the cause
    (NO_GRASP for too_wide, OUT_OF_REACH for unreachable), or the words for it in a goal's
    reason or the report's message."""
    cause = CAUSES[situation]
    if any(failure.cause == cause for failure in report.failures):
        return True
    texts = [str(goal.get("reason") or "") for goal in report.goals] + [report.message or ""]
    return any(word in text.lower() for text in texts for word in CAUSE_WORDS[cause])


def run_order(world, order) -> dict:
    """One order in a fresh engine; a crash is recorded (with its traceback), not raised."""
    started = time.perf_counter()
    row = {"world": world.seed, "item": order.item, "situation": order.situation, "achievable": order.achievable}
    try:
        with Engine(world.scene, seed=world.seed) as engine:
            before = displacement.item_positions(engine.world)
            engine.post_goal(f"(on {order.item} {world.home})")
            report = engine.run(until_idle=False)
            after = displacement.item_positions(engine.world)
            others = displacement.displaced_mm(before, after, order.item)
            picked = displacement.picked_items(engine.kb, before)
            collateral = displacement.collateral_mm(before, after, order.item, picked)
            goal_mm = displacement.goal_offset_mm(engine.world, engine.kb, order.item) if report.success else None
    except Exception as error:  # noqa: BLE001 - an engine crash is a result here
        row.update(ok=False, success=False, digest="crash", reason=f"crash: {type(error).__name__}: {error}",
                   traceback=traceback.format_exc(limit=8), wall_s=time.perf_counter() - started)
        return row
    ok = report.success if order.achievable else (not report.success and right_cause(order.situation, report))
    reasons = [g.get("reason") for g in report.goals if g.get("reason")]
    row.update(ok=bool(ok), success=report.success, digest=report.digest(), status=report.status,
               reason="; ".join(reasons) or report.message, wall_s=time.perf_counter() - started,
               others_displaced_mm=others, collateral_displaced_mm=collateral, goal_offset_mm=goal_mm,
               collateral_items=_moved(before, after, order.item, picked))
    return row


def _moved(before: dict, after: dict, goal_item: str, picked: set[str], *, over_mm: float = 10.0) -> dict[str, float]:
    """The items the robot never picked that moved more than ``over_mm`` (name -> mm): which
    neighbours an order pushed or dragged."""
    moved = {}
    for name in sorted(set(before) - picked - {goal_item}):
        mm = displacement.displaced_mm({name: before[name]}, after, goal_item)
        if mm and mm[0] > over_mm:
            moved[name] = round(mm[0], 1)
    return moved


def run_world(task: tuple[int, bool]) -> list[dict]:
    seed, tabletop = task
    world = (generate_tabletop if tabletop else generate_store)(seed)
    return [run_order(world, order) for order in world.orders]


def world_episode(task: dict) -> dict:
    """The episode runner's function: every order of world ``task["seed"]``."""
    rows = run_world((int(task["seed"]), bool(task["tabletop"])))
    return {"seed": task["seed"], "rows": rows, "success": all(r["ok"] for r in rows)}


def run_all(seeds: list[int], *, tabletop: bool, **runner) -> list[dict]:
    """Every world's orders, ordered by world wherever they ran (``runner``: the keyword
    options of ``knowplan.episodes.run_episodes``: ``ray``, ``out``, ``resume``, ...)."""
    run = run_episodes(world_episode, [{"seed": seed, "tabletop": tabletop} for seed in seeds], desc="worlds",
                       **runner)
    report_crashed(run)
    return [row for world in run.rows for row in world["rows"]]


def _rate(rows: list[dict]) -> float | None:
    return sum(r["ok"] for r in rows) / len(rows) if rows else None


def summarise(rows: list[dict], worlds: int) -> dict:
    achievable = [r for r in rows if r["achievable"]]
    unachievable = [r for r in rows if not r["achievable"]]
    give_up = [r["wall_s"] for r in rows if not r["success"]]
    return {
        "worlds": worlds,
        "orders": len(rows),
        "achievable_success": _rate(achievable),
        "unachievable_clean": _rate(unachievable),
        "median_s_to_give_up": statistics.median(give_up) if give_up else None,
        "by_situation": {s: _rate([r for r in rows if r["situation"] == s]) for s in SITUATIONS},
        "displaced_mm": displacement.summary([mm for r in rows for mm in r.get("others_displaced_mm", [])],
                                             [r.get("goal_offset_mm") for r in rows],
                                             [mm for r in rows for mm in r.get("collateral_displaced_mm", [])]),
        "collateral": [{"world": r["world"], "item": r["item"], "moved_mm": r["collateral_items"]}
                       for r in rows if r.get("collateral_items")],
        "digest": hashlib.sha256(" ".join(r["digest"] for r in rows).encode()).hexdigest()[:16],
    }


def print_table(summary: dict, rows: list[dict]) -> None:
    def show(value):
        return "-" if value is None else f"{value:.2f}"

    print(f"worlds               {summary['worlds']}")
    print(f"orders               {summary['orders']}")
    print(f"achievable success   {show(summary['achievable_success'])}")
    print(f"unachievable clean   {show(summary['unachievable_clean'])}")
    print(f"median s to give up  {show(summary['median_s_to_give_up'])}")
    for situation, rate in summary["by_situation"].items():
        count = sum(r["situation"] == situation for r in rows)
        print(f"  {situation:<14} {show(rate)} ({count} orders)")
    print(f"displaced mm         {summary['displaced_mm']}")
    for moved in summary["collateral"]:
        print(f"  collateral: world {moved['world']} order {moved['item']}: {moved['moved_mm']}")
    print(f"digest               {summary['digest']}")
    for r in rows:
        print(f"  world {r['world']:>3} {r['item']:<20} {r['situation']:<13} {'ok' if r['ok'] else 'FAILED':<6} "
              f"{r['wall_s']:6.1f} s  digest {r['digest']}")
    for r in rows:
        if not r["ok"]:
            print(f"failed: world seed {r['world']} item {r['item']} ({r['situation']}): {r['reason']}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0, help="seed of the first world")
    parser.add_argument("--tabletop", action="store_true", help="generate tabletops instead of stores")
    parser.add_argument("--json", action="store_true")
    add_runner_arguments(parser)
    arguments = parser.parse_args(argv)
    seeds = list(range(arguments.seed, arguments.seed + arguments.worlds))
    rows = run_all(seeds, tabletop=arguments.tabletop, **runner_options(arguments))
    summary = summarise(rows, len(seeds))
    for r in rows:
        if r["digest"] == "crash":
            print(f"crash: world seed {r['world']} item {r['item']}:\n{r['traceback']}", file=sys.stderr)
    if arguments.json:
        print(json.dumps(summary, indent=2))
    else:
        print_table(summary, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main_of(main))
