"""Vision-based docking and recharging (seed 001): seeded docking starts, and a long run of orders.

Docking: ``--starts`` seeded starts in the charging room (``domains/scenes/docking.yaml``), each
0.8..3 m from the dock's face on a ray up to 60 degrees off its normal (the entry angle), with a
random heading; one Dock action each (servo from the camera's view of the ArUco marker), docked
only when the simulator's contact with the charging contacts says so. ``mean_s``: mean simulated
seconds from the start to the contact (a full battery, so no charging time). The paper's system
docked mechanically in 98 % of 50 trials; a cited one took 30.5 s on average.

Long run: ``--orders`` orders in the grocery store with a dock (``grocery_dock.yaml``), one after
another, alternating between bringing an item to the counter and, as the customer's next order,
putting it back on the display (so the store never runs out), three items in turn. The recharge
rule sends the robot to the dock when the battery runs low or before an order it could not
finish; ``ran_flat`` counts runs where the battery reached zero.

    .venv/bin/python benchmarks/docking.py [--starts 100] [--orders 30] [--seed 0] [--json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

import numpy as np

from evaluation.docking import docking_trial
from knowplan.engine import Engine
from planners.recharge import RECHARGE_KIND

ROBOT, DOCK = "robot_1", "dock_1"
LONG_RUN_ITEMS = ("coffee_can_1", "snack_can_1", "soup_can_1")
COUNTER, DISPLAY = "counter_1", "display_1"


def docking_starts(starts: int, seed: int) -> dict:
    trials = []
    if starts <= 0:
        return {"starts": 0, "success": None, "mean_s": None, "max_entry_deg": None, "failed": []}
    with Engine("docking", seed=seed) as engine:
        for index in range(starts):
            trials.append(docking_trial(engine, ROBOT, DOCK, np.random.default_rng(seed * 100_003 + index)))
            _progress(f"start {index}: {trials[-1]['success']} {trials[-1]['sim_s']:.2f} s "
                      f"(entry {trials[-1]['entry_deg']:.0f} deg, {trials[-1]['distance_m']:.2f} m)")
    docked = [t for t in trials if t["success"]]
    return {
        "starts": starts,
        "success": len(docked) / starts if starts else 0.0,
        "mean_s": statistics.fmean(t["sim_s"] for t in docked) if docked else None,
        "max_entry_deg": max((abs(t["entry_deg"]) for t in trials), default=0.0),
        "failed": [{k: t[k] for k in ("distance_m", "entry_deg", "heading_rad", "cause", "message")}
                   for t in trials if not t["success"]],
    }


def long_run(orders: int, seed: int) -> dict:
    served, started = 0, time.perf_counter()
    with Engine("grocery_dock", seed=seed) as engine:
        levels: list[float] = []  # the battery before each action: the run's lowest point
        engine.before_action_hooks.append(lambda _action: levels.append(engine.world.battery.level_wh))
        for index in range(orders):
            item = LONG_RUN_ITEMS[(index // 2) % len(LONG_RUN_ITEMS)]
            to = COUNTER if index % 2 == 0 else DISPLAY
            engine.post_goal(f"(on {item} {to})", kind="order", name=f"order_{index}")
            engine.run(until_idle=False)
            served += int(any(r.goal.name == f"order_{index}" and r.success for r in engine.manager.reports))
            _progress(f"order {index}: served {served}, battery {engine.world.battery.level_wh:.1f} Wh, "
                      f"flat {engine.world.battery.ran_flat}")
        reports = engine.manager.reports
        battery = engine.world.battery
        return {
            "orders": orders, "served": served, "ran_flat": int(battery.ran_flat),
            "recharges": sum(1 for r in reports if r.goal.kind == RECHARGE_KIND and r.success),
            "recharge_goals": sum(1 for r in reports if r.goal.kind == RECHARGE_KIND),
            "lowest_level_wh": min(levels, default=battery.level_wh),
            "driven_m": battery.travelled_m, "charged_wh": battery.charged_wh,
            "sim_s": engine.world.time, "wall_s": time.perf_counter() - started,
        }


def _progress(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--starts", type=int, default=100)
    parser.add_argument("--orders", type=int, default=30)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    arguments = parser.parse_args(argv)
    result = docking_starts(arguments.starts, arguments.seed)
    if arguments.orders > 0:
        result["long_run"] = long_run(arguments.orders, arguments.seed)
    if arguments.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"docking: {result['success']:.2f} of {result['starts']} starts, mean {result['mean_s']} s simulated")
        if "long_run" in result:
            run = result["long_run"]
            print(f"long run: {run['served']}/{run['orders']} orders served, {run['recharges']} recharges, "
                  f"ran flat {run['ran_flat']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
