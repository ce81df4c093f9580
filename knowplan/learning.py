"""Learned tasks at the front door: demonstrations from scene files, and doing a task.

``learn_from_scenes(name, [(before, after), ...])``: each scene file is loaded into a
SimWorld only to render the robot's and the scene's cameras (``sim.depth``); the learner
(``learn``) sees the depth images and the workspace (above the support furniture, known
a priori), never an id or a pose. ``do_task(engine, task)`` grounds the task in the
engine's scene from a cloud of it, turns it into the PDDL goal ``learn/goals.yaml`` names
(``(on_item can_1 box_1)``), lets the engine plan and execute it with OMPL in PyBullet,
then looks again: the run succeeds only if the learned rules hold in the new cloud.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from core.errors import DemonstrationError, QueryError, RuleFileError, TaskGroundingError
from learn import Demonstration, LearnedTask, learn_task, load, recall, remember
from learn.grounding import Grounding, ground, rules_hold
from learn.task import REFERENCE
from learn.observe import track
from learn.scene import describe
from perception import PerceptionParams, Recognisers, clouds_from_views, preprocess, segment
from sim import SimWorld, load_scene
from sim.depth import depth_views, workspace_bounds
from tmi.actions.hang_on import SEEN_AT, SEEN_FEATURE

LEARNED_VARIABLE = "KNOWPLAN_LEARNED_DIR"
NON_SUPPORTS = {"Basket"}           # containers: things are dropped into them, not stood on them


def learned_dir() -> Path:
    """``$KNOWPLAN_LEARNED_DIR``, else ``$XDG_DATA_HOME/knowplan/learned`` (``~/.local/share/...``)."""
    if os.environ.get(LEARNED_VARIABLE):
        return Path(os.environ[LEARNED_VARIABLE])
    data_home = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(data_home) / "knowplan" / "learned"


def task_file(name: str) -> Path:
    return learned_dir() / f"{name}.json"


def save_task(task: LearnedTask) -> Path:
    path = task_file(task.name)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        return task.save(path)
    except OSError as error:
        raise RuleFileError(f"{path}: cannot write the learned task: {error.strerror or error}") from None


def support_of(scene, robot) -> object:
    """The furniture the robot works on: the nearest one with a support level that is not a container."""
    base = np.asarray(robot.base_pose().position[:2])
    candidates = [f for f in scene.furniture if f.levels and f.kind not in NON_SUPPORTS]
    if not candidates:
        raise TaskGroundingError(f"scene {scene.name}: no furniture to work on (a table or counter with a level)")
    return min(candidates, key=lambda f: (float(np.hypot(f.pose.x - base[0], f.pose.y - base[1])), f.id))


def cloud_of_world(world: SimWorld, *, seed: int = 0, look_at=()) -> np.ndarray:
    """One cloud of the workspace from the robot's camera (two looks over the support, then one
    at each point of ``look_at``) and the scene's cameras."""
    support = support_of(world.scene, world.robot)
    bounds = workspace_bounds(support, height_m=0.5)
    top = support.levels[0]
    centre = np.array([support.pose.x, support.pose.y])
    across = np.array([-np.sin(support.pose.yaw), np.cos(support.pose.yaw)]) * support.size[1] / 4
    looks = [(*(centre + s * across), top) for s in (-1, 1)] + [tuple(float(v) for v in p) for p in look_at]
    return clouds_from_views(depth_views(world, look_points=looks, seed=seed), bounds=bounds)


def demonstration_from_scenes(before, after, *, seed: int = 0, name: str = "demonstration") -> Demonstration:
    clouds = []
    for path in (before, after):
        with SimWorld(load_scene(path), seed=seed) as world:
            clouds.append(cloud_of_world(world, seed=seed))
    return Demonstration(clouds[0], clouds[1], name)


def learn_from_scenes(name: str, pairs, *, min_support: int | None = None, recognisers: Recognisers | None = None,
                      params: PerceptionParams = PerceptionParams(), on_demo=None, seed: int = 0) -> LearnedTask:
    demos = [demonstration_from_scenes(b, a, seed=seed + n, name=f"demonstration {n + 1} ({Path(b).name} -> "
                                                                 f"{Path(a).name})")
             for n, (b, a) in enumerate(pairs)]
    return learn_task(name, demos, min_support=min_support, recognisers=recognisers or Recognisers.all(),
                      params=params, on_demo=on_demo)


def find_task(name: str, kb=None) -> LearnedTask:
    """The task the KB holds under ``name``, else the one saved in ``learned_dir()``."""
    if kb is not None:
        try:
            return LearnedTask(name, recall(kb, name))
        except QueryError:          # the KB was not told of it: the saved file, if any
            pass
    path = task_file(name)
    if not path.exists():
        raise RuleFileError(f"no learned task {name!r}: {path} does not exist; learn it first "
                            f"(knowplan learn {name} --demo BEFORE AFTER)")
    return load(path)


@dataclass
class DoReport:
    """What ``do_task`` did: the grounding, the goal, the execution, whether the rules hold after."""

    task: str
    success: bool
    goal: str = ""
    roles: dict = field(default_factory=dict)
    rules_held: dict = field(default_factory=dict)
    execution: object = None
    message: str = ""


def recognisers_for(task: LearnedTask) -> Recognisers:
    names = {r.subject_feature for r in task.rules} | {r.object_feature for r in task.rules}
    return Recognisers.named(sorted(names) + sorted({r.relation for r in task.rules}))


def do_task(engine, task: LearnedTask, *, params: PerceptionParams = PerceptionParams()) -> DoReport:
    """Ground ``task`` in the engine's scene, plan and execute its goal, and check it by looking."""
    recognisers = recognisers_for(task) if task.rules else Recognisers.all()
    before = cloud_of_world(engine.world, seed=engine.seed)
    objects = segment(preprocess(before, params), params)
    scene = describe(objects, recognisers, params)
    grounding = ground(task, scene, params=params)
    seen = detections_of(engine, {o.id: o.center for o in objects if o.id in grounding.roles.values()})
    ids = {name: detection.id for name, detection in seen.items()}
    tell_features(engine.kb, scene, seen)
    goal = grounding.goal(ids)
    engine.post_goal(goal)
    execution = engine.run()
    engine.world.settle(1.0)              # physics is the judge: what stays where it was put
    # the checking look: also at where the moved object was to go, the reference object (a
    # thin loop hung on a peg, seen from above only, showed its far arm by a few points)
    reference = next(o.center for o in objects if o.id == grounding.roles[REFERENCE])
    after = cloud_of_world(engine.world, seed=engine.seed + 1, look_at=[reference])
    held = _check(task, grounding, before, after, recognisers, params)
    success = bool(execution.success and all(held.values()))
    message = "; ".join(f"{rule}: {'holds' if ok else 'does not hold'}" for rule, ok in held.items())
    return DoReport(task.name, success, goal, {r: ids[o] for r, o in grounding.roles.items()}, held, execution,
                    message)


def _check(task, grounding: Grounding, before, after, recognisers, params) -> dict[str, bool]:
    try:
        tracked = track(before, after, params, what=f"{task.name}: the check")
    except DemonstrationError:
        # an object left the table (a failed run took it home): no rule can hold between them
        return {" ".join(rule.as_row()): False for rule in task.rules}
    scene = describe(tracked.after, recognisers, params)
    return {" ".join(rule.as_row()): rules_hold([rule], scene, grounding.roles, params) for rule in task.rules}


def tell_features(kb, scene, seen: dict) -> None:
    """Tell the KB what perception saw of the grounded objects, for the TMI handler that poses
    the goal from their features (``tmi/actions/hang_on.py``): ``seen_at(Individual, X, Y, Z,
    Yaw)``, the detection's pose, and ``seen_feature(Individual, Kind, X, Y, Z, Top, Yaw,
    Extent)``, each feature's centre, top height, the yaw of its axis (a hole: its ``normal``;
    else its box's first axis) and its extent along it, in the world. What was told of them
    before goes."""
    kb.declare_told(SEEN_FEATURE, 8)
    kb.declare_told(SEEN_AT, 5)
    for name, detection in seen.items():
        kb.retract(SEEN_FEATURE, detection.id, "K", "X", "Y", "Z", "T", "W", "E")
        kb.retract(SEEN_AT, detection.id, "X", "Y", "Z", "W")
        kb.tell(SEEN_AT, detection.id, *(round(float(v), 5) for v in detection.pose.position),
                round(float(detection.pose.yaw), 5))
        for feature in scene.features_of(name):
            box = feature.bbox
            normal = feature.attributes.get("normal")
            axis = int(np.argmax(np.abs(box.rotation.T @ np.asarray(normal, float)))) if normal is not None else 0
            direction = box.rotation[:, axis]
            kb.tell(SEEN_FEATURE, detection.id, feature.type, *(round(float(v), 5) for v in box.center),
                    round(float(box.corners()[:, 2].max()), 5), round(math.atan2(direction[1], direction[0]), 5),
                    round(float(box.extents[axis]), 5))


def identify(engine, centres: dict[str, np.ndarray], *, max_distance_m: float = 0.06) -> dict[str, str]:
    """KB ids of the cloud's objects (``detections_of``)."""
    return {name: d.id for name, d in detections_of(engine, centres, max_distance_m=max_distance_m).items()}


def detections_of(engine, centres: dict[str, np.ndarray], *, max_distance_m: float = 0.06) -> dict:
    """The detections of the cloud's objects: the robot's object detector (``sim.perception``)
    names what it sees, each cloud object takes the detection nearest its centre."""
    ids = {}
    for name, centre in centres.items():
        detections = engine.perception.perceive(tuple(centre))
        best = min(detections, key=lambda d: float(np.linalg.norm(np.asarray(d.pose.position[:2]) - centre[:2])),
                   default=None)
        if best is None or np.linalg.norm(np.asarray(best.pose.position[:2]) - centre[:2]) > max_distance_m:
            raise TaskGroundingError(f"the object seen at {np.round(centre, 3).tolist()} is not one the "
                                     f"detector names (nearest detection "
                                     f"{'none' if best is None else best.id})")
        ids[name] = best
    return ids


__all__ = ["DoReport", "cloud_of_world", "demonstration_from_scenes", "do_task", "find_task", "learn_from_scenes",
           "learned_dir", "remember", "save_task", "task_file"]
