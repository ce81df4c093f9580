"""Picking-motion planning time on grocery.yaml (the paper's footnote 4: 2.93 s with
RRTConnect, 3.25 s with BiTRRT over 10 repetitions).

For each front-row item of the display shelf the mobile Panda, parked in front of the
display, plans ready -> pregrasp -> grasp with a horizontal side grasp computed from the
item's ground-truth pose (approach along the shelf's -x, its front being its local +x
face; pregrasp 10 cm back). IK goals are computed once per item (seeded); the timed part
is OMPL planning of both segments. During pregrasp -> grasp the target item is not an
obstacle (the open gripper closes around it; MoveIt's pick pipeline allows the same).

BiTRRT is not exposed by the ompl 2.0.1 PyPI bindings (neither is TRRT); the "BiTRRT"
entry then runs BKPIECE1, the other bidirectional tree planner the bindings have, and
says so in its ``planner`` field.

By default each query first checks the straight joint-space segment (``try_direct``);
``--no-direct`` sends every query through the OMPL planner, as MoveIt would.

Each planner call stops on a budget of validity checks (``--max-checks``, default
``DEFAULT_MAX_CHECKS``), not on seconds; the table gives the median validity checks of a
query (both segments) beside its median time.

``--collision-model spheres`` makes OMPL's validity checks through the sphere model
(``planners.motion.spheres``; the same answers, certification stays exact).

    python benchmarks/motion.py [--reps 20] [--json] [--plot FILE] [--no-direct] [--max-checks N]
                                [--collision-model spheres|exact]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
import zlib
from pathlib import Path

import numpy as np
import pybullet as p

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kb.geometry import Pose  # noqa: E402
from planners.motion import (DEFAULT_MAX_CHECKS, ArmMotionPlanner, CollisionChecker, InverseKinematics,  # noqa: E402
                             planner_names)
from planners.motion.arm import COLLISION_MODELS, DEFAULT_COLLISION_MODEL  # noqa: E402

SCENE = "grocery"
SHELF = "display_1"
PREGRASP_BACK = 0.10
BASE_CLEARANCE = 0.25  # chassis front to shelf front: the shoulder then sits ~0.55 m from the front row


def substitute(name: str) -> str:
    """The planner run for ``name``: itself if the bindings have it, else the closest one."""
    if name in planner_names():
        return name
    if name == "BiTRRT":
        for candidate in ("TRRT", "BKPIECE1", "LBKPIECE1"):
            if candidate in planner_names():
                return candidate
    raise SystemExit(f"planner {name!r} is not in the bindings; known: {', '.join(planner_names())}")


# --------------------------------------------------------------------------- world
def _box(client, centre, half, yaw=0.0, colour=(0.7, 0.7, 0.7, 1.0)) -> int:
    shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
    visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=colour, physicsClientId=client)
    return p.createMultiBody(0, shape, visual, basePosition=centre,
                             baseOrientation=p.getQuaternionFromEuler((0, 0, yaw)), physicsClientId=client)


def _furniture_bodies(client, furniture) -> list[int]:
    """Boards, sides and back of a shelf (or one solid box), as static boxes."""
    depth, width, height = furniture.size
    t = furniture.board
    frame = furniture.world_from_furniture()
    parts = []  # (local centre, half extents)
    if furniture.cls == "Shelf":
        for level in furniture.levels:
            parts.append(((0.0, 0.0, level - t / 2), (depth / 2, width / 2, t / 2)))
        parts.append(((0.0, 0.0, height - t / 2), (depth / 2, width / 2, t / 2)))
        for side in (-1, 1):
            parts.append(((0.0, side * (width / 2 - t / 2), height / 2), (depth / 2, t / 2, height / 2)))
        parts.append(((-depth / 2 + t / 2, 0.0, height / 2), (t / 2, width / 2, height / 2)))
    else:
        parts.append(((0.0, 0.0, height / 2), (depth / 2, width / 2, height / 2)))
    return [_box(client, frame.transform_point(c), h, furniture.pose.yaw) for c, h in parts]


def _item_body(client, scene, item) -> int:
    pose = scene.item_world_pose(item)
    sx, sy, sz = item.size
    if item.shape == "cylinder":
        shape = p.createCollisionShape(p.GEOM_CYLINDER, radius=sx / 2, height=sz, physicsClientId=client)
    else:
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=(sx / 2, sy / 2, sz / 2), physicsClientId=client)
    return p.createMultiBody(item.mass, shape, basePosition=pose.position, baseOrientation=pose.orientation,
                             physicsClientId=client)


class World:
    """What the benchmark needs of a world: scene, robot, client, bodies by name, true poses."""

    def __init__(self):
        import sim

        self.scene = sim.load_scene(SCENE)
        self._sim = None
        if hasattr(sim, "SimWorld"):  # the simulator's own world builder
            self._sim = sim.SimWorld(self.scene)
            self.client, self.robot = self._sim.client, self._sim.robot
            names = [f.id for f in self.scene.furniture] + [i.id for i in self.scene.items]
            self.bodies = {name: self._sim.body_of(name) for name in names}
        else:  # fallback: static boxes and cylinders from the scene file
            self.client = p.connect(p.DIRECT)
            self.bodies = {}
            for furniture in self.scene.furniture:
                for k, body in enumerate(_furniture_bodies(self.client, furniture)):
                    self.bodies[f"{furniture.id}#{k}"] = body
            for item in self.scene.items:
                self.bodies[item.id] = _item_body(self.client, self.scene, item)
            self.robot = sim.Robot(self.client, self.scene.robot.model)

    def true_pose(self, item_id: str) -> Pose:
        """Ground truth of an item (benchmarks may use it; the planner stack never does)."""
        if self._sim is not None:
            return self._sim.ground_truth_pose(item_id)
        return self.scene.item_world_pose(item_id)

    def close(self) -> None:
        if self._sim is not None:
            self._sim.close()
        else:
            p.disconnect(self.client)


def park_in_front(scene, robot) -> None:
    """Base facing the display, its chassis BASE_CLEARANCE in front of the shelf's front face."""
    shelf = scene.furniture_by_id(SHELF)
    frame = shelf.world_from_furniture()
    distance = shelf.size[0] / 2 + 0.25 + BASE_CLEARANCE  # chassis half-depth 0.25
    x, y, _ = frame.transform_point((distance, 0.0, 0.0))
    robot.set_base_pose(x, y, shelf.pose.yaw + math.pi)


def side_grasp(scene, item, centre: Pose) -> tuple[Pose, Pose]:
    """(pregrasp, grasp) poses of the grasp centre at ``centre``: gripper z along the shelf's -x, fingers across y."""
    shelf = scene.furniture_by_id(item.placement.on)
    yaw = shelf.pose.yaw
    approach = np.array([-math.cos(yaw), -math.sin(yaw), 0.0])  # into the shelf
    closing = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
    rotation = np.column_stack([np.cross(closing, approach), closing, approach])
    grasp = np.eye(4)
    grasp[:3, :3], grasp[:3, 3] = rotation, centre.position
    pregrasp = grasp.copy()
    pregrasp[:3, 3] -= PREGRASP_BACK * approach
    return Pose.from_matrix(pregrasp), Pose.from_matrix(grasp)


def front_items(scene):
    """Front-row items of the display (the largest offset x on each level)."""
    items = scene.items_on(SHELF)
    front_x = max(i.placement.offset[0] for i in items)
    return [i for i in items if abs(i.placement.offset[0] - front_x) < 1e-9]


# --------------------------------------------------------------------------- run
def goals(world: World, items):
    """IK goals (pregrasp_q, grasp_q) per item; items without collision-free IK are reported."""
    robot, bodies = world.robot, world.bodies
    obstacles = list(bodies.values())
    limits = robot.arm_limits()
    found, missing = {}, []
    for item in items:
        pre_pose, grasp_pose = side_grasp(world.scene, item, world.true_pose(item.id))
        full = CollisionChecker(robot.client, robot.body, robot.arm_joints, obstacles=obstacles)
        near = CollisionChecker(robot.client, robot.body, robot.arm_joints,
                                obstacles=[b for b in obstacles if b != bodies[item.id]])
        rng = np.random.default_rng(0)
        pre = InverseKinematics(robot.client, robot.body, robot.arm_joints, robot.ee_link, limits,
                                ready_q=robot.ready_configuration, checker=full).solve(
            pre_pose, rng=rng, random_seeds=20, collision_free=True)
        grasp = None
        if pre is not None:
            grasp = InverseKinematics(robot.client, robot.body, robot.arm_joints, robot.ee_link, limits,
                                      ready_q=pre, checker=near).solve(
                grasp_pose, seeds=[pre, *[rng.uniform(*limits) for _ in range(20)]], collision_free=True)
        if pre is None or grasp is None:
            missing.append(item.id)
        else:
            found[item.id] = (pre, grasp, full, near)
    return found, missing


def _p95(values):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, math.ceil(0.95 * len(ordered)) - 1)]


def path_rad(path) -> float:
    """Joint-space length of a path (rad, L2 over the joints, summed over its edges)."""
    return float(sum(np.linalg.norm(np.asarray(b) - np.asarray(a)) for a, b in zip(path, path[1:])))


def fine_valid(checker, path, step_rad: float = 0.005) -> bool:
    """The independent judge: every state of ``path``'s edges, at most ``step_rad`` apart in
    every joint, is free (the checker's own margins, no certificate trusted)."""
    with checker.preserved_state():
        for a, b in zip(path, path[1:]):
            count = max(1, int(math.ceil(np.max(np.abs(b - a)) / step_rad)))
            if not all(checker.is_valid(a + (b - a) * (k / count)) for k in range(1, count + 1)):
                return False
    return True


def run(planner_key: str, goals_by_item, ready, reps: int, progress, *, direct: bool = True,
        max_checks: int = DEFAULT_MAX_CHECKS, collision_model: str = DEFAULT_COLLISION_MODEL) -> dict:
    """Success, time and validity checks of ready -> pregrasp -> grasp (one query = both segments)."""
    name = substitute(planner_key)
    times, query_checks, lengths, solved, validated = [], [], [], 0, 0
    for item_id, (pre, grasp, full, near) in goals_by_item.items():
        for rep in range(reps):
            seed = 1000 * rep + zlib.crc32(item_id.encode()) % 997
            options = dict(planner=name, seed=seed, try_direct=direct, max_checks=max_checks,
                           collision_model=collision_model)
            first = ArmMotionPlanner(full, **options).plan(ready, pre)
            second = ArmMotionPlanner(near, **options).plan(pre, grasp) if first.solved else None
            times.append(first.planning_time_s + (second.planning_time_s if second else 0.0))
            query_checks.append(first.validity_checks + (second.validity_checks if second else 0))
            solved += bool(second and second.solved)
            if second and second.solved:
                lengths.append(path_rad(first.path) + path_rad(second.path))
            validated += bool(second and second.solved and fine_valid(full, first.path) and fine_valid(near, second.path))
            progress.update(1)
    seconds = sum(times)
    return {
        "success": solved / len(times),
        "success_validated": validated / len(times),  # re-checked at 0.005 rad (fine_valid)
        "median_s": statistics.median(times),
        "p95_s": _p95(times),
        "median_checks": statistics.median(query_checks),
        "p95_checks": _p95(query_checks),
        "max_checks": max_checks,
        "path_rad": statistics.median(lengths) if lengths else None,  # median joint-space length of solved queries
        "checks_per_s": sum(query_checks) / seconds if seconds else 0.0,
        "planner": name,
        "collision_model": collision_model,
        "_times": times,
    }


def plot(results: dict, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axis = plt.subplots(figsize=(6, 4))
    labels = [f"{key}\n({r['planner']})" if r["planner"] != key else key for key, r in results.items()]
    axis.boxplot([r["_times"] for r in results.values()])
    axis.set_xticks(range(1, len(labels) + 1), labels)
    axis.axhline(0.3, linestyle="--", color="grey", label="target median 0.3 s")
    axis.set_ylabel("planning time ready -> pregrasp -> grasp (s)")
    axis.set_title("grocery.yaml, display_1 front items")
    axis.legend()
    figure.tight_layout()
    figure.savefig(path)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=20)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--plot", metavar="FILE", help="save a box plot of the planning times")
    parser.add_argument("--no-direct", action="store_true",
                        help="skip the straight-segment check: every query goes through the OMPL planner")
    parser.add_argument("--max-checks", type=int, default=DEFAULT_MAX_CHECKS,
                        help=f"validity-check budget of each planner call (default {DEFAULT_MAX_CHECKS})")
    parser.add_argument("--collision-model", choices=COLLISION_MODELS, default=DEFAULT_COLLISION_MODEL,
                        help=f"validity checks while planning (default {DEFAULT_COLLISION_MODEL}); certification is exact")
    args = parser.parse_args(argv)
    from tqdm import tqdm

    world = World()
    try:
        scene, robot = world.scene, world.robot
        park_in_front(scene, robot)
        robot.set_arm_configuration(robot.ready_configuration)
        ready = np.asarray(robot.ready_configuration, float)
        began = time.perf_counter()
        goals_by_item, missing = goals(world, front_items(scene))
        ik_seconds = time.perf_counter() - began
        keys = ["RRTConnect", "BiTRRT"]
        with tqdm(total=len(keys) * len(goals_by_item) * args.reps, file=sys.stderr, desc="motion") as progress:
            results = {key: run(key, goals_by_item, ready, args.reps, progress, direct=not args.no_direct,
                                max_checks=args.max_checks, collision_model=args.collision_model) for key in keys}
    finally:
        world.close()
    if args.plot:
        plot(results, args.plot)
    public = {key: {k: v for k, v in r.items() if not k.startswith("_")} for key, r in results.items()}
    if args.json:
        print(json.dumps(public))
        return 0
    print(f"scene {SCENE}: {len(goals_by_item)} front items of {SHELF} with IK goals ({ik_seconds:.2f} s of IK)"
          + (f"; no collision-free IK for {', '.join(missing)}" if missing else ""))
    for key, r in public.items():
        label = key if r["planner"] == key else f"{key} (absent; ran {r['planner']})"
        print(f"{label:32s} success {r['success']:.2f} (validated {r['success_validated']:.2f})  median {r['median_s']:.3f} s  p95 {r['p95_s']:.3f} s  "
              f"median {r['median_checks']:.0f} checks  path {r['path_rad'] or 0:.2f} rad  p95 {r['p95_checks']:.0f} checks  "
              f"{r['checks_per_s']:.0f} checks/s  (budget {r['max_checks']} checks per call)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
