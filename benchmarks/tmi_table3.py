"""Table 3 of the paper (section IV.C.4): TMI + AM generating grasp poses and motions in clutter.

Set 1: eight objects that can be grasped from any direction (cylinders) are placed
uniformly at random in a confined shelf space; the robot plans a grasp of each of the
four front objects (Locations 1-4, left to right as the robot sees them).
Set 2: a box that can only be grasped across its narrow side (limited reachable
directions) stands at the centre, rotated -40, 0 or 40 degrees (Orientations 1-3),
among randomly placed neighbours.

350 seeded instances in all (Set 1: 50 arrangements x 4 locations; Set 2: 50 x 3).
Per row: the success rate of finding grasp poses and collision-free motions within
the TMI's 11 yaw tries, the mean number of tries, and the mean motion planning time
until success (successful instances).

The robot stands at one base pose in front of the shelf (computed by the TMI for the
middle of the front row) and believes the object poses it would have perceived (the
benchmark tells the KB the poses, as perception would, so the figures measure the TMI
and the motion planner, not perception).

Usage::

    python benchmarks/tmi_table3.py [--instances N] [--json] [--plot FILE] [--seed S]
        [--ray auto|HOST:PORT] [--cpus N] [--out FILE.jsonl | --resume FILE.jsonl]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

from knowplan.episodes import add_runner_arguments, main_of, report_crashed, run_episodes, runner_options

SHELF = {"id": "shelf_1", "cls": "Shelf", "pose": {"x": 0.0, "y": 0.0, "yaw": 0.0}, "size": [0.4, 0.8, 1.25],
         "levels": [0.3, 0.8], "board": 0.02, "colour": [0.8, 0.75, 0.65]}
CYLINDER = {"shape": "cylinder", "size": [0.066, 0.066, 0.12], "cls": "SodaCan", "mass": 0.3}
TARGET_BOX = {"shape": "box", "size": [0.12, 0.065, 0.16], "cls": "CookieBox", "mass": 0.2}
LEVEL = 1
FRONT_X = (0.07, 0.13)  # furniture-frame x range of the front row (front face at 0.2)
BACK_X = (-0.12, -0.02)
LANES = (-0.24, -0.08, 0.08, 0.24)  # y centres of the four front locations (world -y = robot's left)
LANE_JITTER = 0.025
ORIENTATIONS_DEG = (-40.0, 0.0, 40.0)


def _free(points, xy, min_gap) -> bool:
    """Bounding squares apart by ``min_gap`` (the scene validator compares bounding boxes)."""
    return all(max(abs(xy[0] - q[0]), abs(xy[1] - q[1])) >= min_gap for q in points)


def _sample(rng, region, taken, min_gap, tries=500):
    for _ in range(tries):
        xy = (rng.uniform(*region[0]), rng.uniform(*region[1]))
        if _free(taken, xy, min_gap):
            return xy
    raise RuntimeError(f"could not place an object in {region} with gap {min_gap}")


def set1_arrangement(rng) -> list[dict]:
    """Four front objects (one per location, jittered) and four anywhere behind them."""
    items, taken = [], []
    gap = CYLINDER["size"][0] + 0.012
    for k, lane in enumerate(LANES):
        xy = _sample(rng, (FRONT_X, (lane - LANE_JITTER, lane + LANE_JITTER)), taken, gap)
        taken.append(xy)
        items.append(_item(f"soda_can_{k + 1}", CYLINDER, xy, 0.0))
    for k in range(4):
        xy = _sample(rng, (BACK_X, (-0.34, 0.34)), taken, gap)
        taken.append(xy)
        items.append(_item(f"soda_can_{k + 5}", CYLINDER, xy, 0.0))
    return items


def _in_corridor(xy, target_xy, yaw: float, half_width: float = 0.12) -> bool:
    """Whether a point lies in the strip the hand sweeps when it approaches the target
    along its reachable direction (the box's +x face, turned by ``yaw``): in front of the
    target and within the hand's half-width (the Panda hand is 0.21 m wide) of its axis."""
    axis = np.array([math.cos(yaw), math.sin(yaw)])
    d = np.asarray(xy) - np.asarray(target_xy)
    along = float(d @ axis)
    across = abs(float(d @ np.array([-axis[1], axis[0]])))
    return along > 0.0 and across < half_width


def set2_arrangement(rng, orientation_deg: float) -> list[dict]:
    """The target box at the centre of the front row, rotated; neighbours at random,
    kept out of the corridor in front of the target's graspable face (the only way it can
    be reached: a neighbour there makes the instance BLOCKED_BY, not a grasping test)."""
    target_xy = (0.09, 0.0)
    items = [_item("cookie_box_1", TARGET_BOX, target_xy, math.radians(orientation_deg))]
    taken = [target_xy]
    gap = CYLINDER["size"][0] + 0.012
    target_gap = 0.5 * math.hypot(*TARGET_BOX["size"][:2]) + 0.5 * CYLINDER["size"][0] + 0.03
    count = 0
    while count < 6:
        xy = _sample(rng, ((-0.12, 0.13), (-0.34, 0.34)), taken, gap)
        if math.hypot(xy[0] - target_xy[0], xy[1] - target_xy[1]) < target_gap:
            continue
        if _in_corridor(xy, target_xy, math.radians(orientation_deg)):
            continue
        taken.append(xy)
        items.append(_item(f"soda_can_{count + 1}", CYLINDER, xy, 0.0))
        count += 1
    return items


def _item(item_id: str, spec: dict, xy, yaw: float) -> dict:
    return {"id": item_id, "cls": spec["cls"], "shape": spec["shape"], "size": list(spec["size"]), "mass": spec["mass"],
            "placement": {"on": SHELF["id"], "level": LEVEL, "offset": [float(xy[0]), float(xy[1])], "yaw": float(yaw)}}


def scene_dict(items: list[dict], robot_base) -> dict:
    return {"name": "table3", "robot": {"model": "mobile_panda", "id": "robot_1",
                                        "base": {"x": robot_base[0], "y": robot_base[1], "yaw": robot_base[2]}},
            "furniture": [SHELF], "items": items}


# ---------------------------------------------------------------------- one instance
def _kb_for(scene, robot):
    from kb.knowledge_base import KnowledgeBase

    kb = KnowledgeBase(loader="rdflib")
    for f in scene.furniture:
        kb.add_furniture(f.id, f.cls, pose=f.world_from_furniture(), size=f.size, levels=f.levels)
    for it in scene.items:
        kb.add_item(it.id, it.cls, size=it.size, mass=it.mass, believed_at=it.believed_at)
    kb.add_robot(scene.robot.id, hand=robot.hand_id, base_pose=robot.base_pose(), time=0.0)
    return kb


def run_instance(items: list[dict], target: str, *, seed: int, planner: str = "RRTConnect") -> dict:
    """Plan a pick of ``target`` among ``items``; success, tries, motion planning seconds."""
    from sim import SimWorld
    from sim.scene import scene_from_dict
    from tmi import poses as ps
    from knowplan.assembly import tmi_for_world

    scene = scene_from_dict(scene_dict(items, (1.0, 0.0, math.pi)), source=f"table3[{seed}]")
    world = SimWorld(scene, seed=seed)
    kb = _kb_for(scene, world.robot)
    try:
        robot = world.robot
        shapes = {it.id: it.shape for it in scene.items}
        tmi = tmi_for_world(world, kb, None, motion=planner, seed=seed, shape_of=shapes.get)
        # the robot stands where the TMI puts it for the middle of the front row
        furniture = ps.furniture_of(kb, SHELF["id"])
        centre = furniture.pose.transform_point((float(np.mean(FRONT_X)), 0.0, 0.0))
        base = ps.base_pose_for_point(furniture, centre, tmi.ctx.base_model)
        robot.set_base_pose(base.position[0], base.position[1], base.yaw)
        kb.set_robot_base(base, world.time)
        for it in scene.items:  # what perception would have told the KB
            kb.perceive(it.id, it.cls, world.ground_truth_pose(it.id), it.size, 1.0, world.time)
        began = time.perf_counter()
        outcome, _ = tmi.plan_pick(target, SHELF["id"])
        return {"success": bool(outcome.success), "tries": int(outcome.tries),
                "time_s": float(outcome.timings.get("motion", 0.0)), "wall_s": time.perf_counter() - began,
                "cause": outcome.cause.name if outcome.cause else None, "message": outcome.message}
    finally:
        kb.close()
        world.close()


def table3_episode(task: dict) -> dict:
    """The episode runner's function: one instance, its row and seed kept with its result."""
    result = run_instance(task["items"], task["target"], seed=task["seed"], planner=task["planner"])
    return {"seed": task["seed"], "group": task["group"], "row": task["row"], **result}


def instances(total: int, seed: int):
    """(set, row, items, target, seed) for ``total`` instances split 4:3 like 200:150."""
    set1_arrangements = max(1, round(total * 200 / 350 / 4))
    set2_per_orientation = max(1, round(total * 150 / 350 / 3))
    rng = np.random.default_rng(seed)
    for k in range(set1_arrangements):
        items = set1_arrangement(rng)
        for loc in range(4):
            yield "set1", f"loc{loc + 1}", items, f"soda_can_{loc + 1}", seed * 100003 + k * 10 + loc
    for k in range(set2_per_orientation):
        for ori, degrees in enumerate(ORIENTATIONS_DEG):
            yield "set2", f"ori{ori + 1}", set2_arrangement(rng, degrees), "cookie_box_1", seed * 100003 + 50000 + k * 10 + ori


def summarise(results: dict) -> dict:
    table = {"set1": {}, "set2": {}}
    total = wins = 0
    for (group, row), runs in sorted(results.items()):
        ok = [r for r in runs if r["success"]]
        table[group][row] = {
            "success": len(ok) / len(runs),
            "tries": float(np.mean([r["tries"] for r in ok])) if ok else None,
            "time_s": float(np.mean([r["time_s"] for r in ok])) if ok else None,
            "n": len(runs),
        }
        total += len(runs)
        wins += len(ok)
    table["overall_success"] = wins / total if total else 0.0
    table["instances"] = total
    return table


def print_table(table: dict) -> None:
    print(f"{'row':<14}{'success':>9}{'tries':>8}{'time (s)':>10}{'n':>6}")
    for group, label in (("set1", "Location"), ("set2", "Orientation")):
        for row, values in table[group].items():
            tries = "-" if values["tries"] is None else f"{values['tries']:.2f}"
            secs = "-" if values["time_s"] is None else f"{values['time_s']:.3f}"
            print(f"{group} {label[:3]} {row[-1]:<5}{values['success'] * 100:>8.1f}%{tries:>8}{secs:>10}{values['n']:>6}")
    print(f"overall success {table['overall_success'] * 100:.1f}% over {table['instances']} instances")


def plot(table: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [(f"{g}/{r}", v) for g in ("set1", "set2") for r, v in table[g].items()]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.5))
    for ax, key, title in zip(axes, ("success", "tries", "time_s"), ("success rate", "mean tries", "planning time (s)")):
        ax.bar([name for name, _ in rows], [v[key] or 0.0 for _, v in rows], color="tab:blue")
        ax.set_title(title)
        ax.tick_params(axis="x", rotation=45)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instances", type=int, default=350, help="total instances (default 350, as in the paper)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--planner", default="RRTConnect")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    parser.add_argument("--plot", metavar="FILE", help="write a bar chart of the rows")
    parser.add_argument("--verbose", action="store_true", help="print every failure to stderr")
    add_runner_arguments(parser)
    args = parser.parse_args(argv)
    tasks = [{"seed": seed, "group": group, "row": row, "items": items, "target": target, "planner": args.planner}
             for group, row, items, target, seed in instances(args.instances, args.seed)]
    run = run_episodes(table3_episode, tasks, desc="table3", **runner_options(args))
    report_crashed(run)
    results: dict = {}
    for result in run.rows:
        results.setdefault((result["group"], result["row"]), []).append(result)
        if args.verbose and not result["success"]:
            print(f"{result['group']}/{result['row']} seed {result['seed']}: {result['cause']} {result['message']}",
                  file=sys.stderr)
    table = summarise(results)
    if args.plot:
        plot(table, args.plot)
    if args.json:
        print(json.dumps(table))
    else:
        print_table(table)
    return 0


if __name__ == "__main__":
    sys.exit(main_of(main))
