"""Fixtures for the task-planning tests: a small grocery KB and a scripted executor.

``ScriptedExecutor`` is not a mock of any knowplan component: it implements the
``Executor`` interface by updating the real knowledge base the way the TMI and the
simulator would (perception events for FindObj, grasped/released for picks and
releases, base poses for MoveBase) from a scripted ground truth, and fails on command.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import pytest

from kb import KnowledgeBase
from core.geometry import Pose
from planners.actions import Action, Cause, Outcome
from planners.task import TaskPlanner

ENGINES = ["fast-downward", "pyperplan"]
HAND = "hand_1"
FURNITURE = {  # id: (class, x, y, (depth, width, height), levels)
    "counter_1": ("Counter", 0.0, 0.0, (0.6, 1.2, 0.9), [0.9]),
    "display_1": ("Shelf", 0.0, 3.0, (0.4, 1.2, 1.2), [0.45, 0.8, 1.15]),
    "storage_1": ("Shelf", 0.0, -3.0, (0.4, 1.2, 1.2), [0.45, 0.8, 1.15]),
}
ROLES = {"counter_1": ["home"], "display_1": ["display"], "storage_1": ["storage"]}
SIZES = {"CoffeeCan": (0.07, 0.07, 0.12), "CookieBox": (0.05, 0.15, 0.2), "SnackCan": (0.07, 0.07, 0.15)}
SLOTS = [-0.45, -0.3, -0.15, 0.0, 0.15, 0.3, 0.45]  # y offsets along a shelf board


def class_of_id(item: str) -> str:
    return "".join(part.capitalize() for part in item.split("_")[:-1])


@dataclass
class Spot:
    """Where an item truly is: furniture, level index, y offset, x offset (+ = towards the front)."""

    place: str
    level: int = 1
    y: float = 0.0
    x: float = 0.0


def world_pose(spot: Spot, size: tuple[float, float, float]) -> Pose:
    _, fx, fy, _, levels = FURNITURE[spot.place]
    return Pose.from_xyz_yaw(fx + spot.x, fy + spot.y, levels[spot.level] + size[2] / 2, 0.0)


def front_pose(place: str, y: float = 0.0, closer: float = 0.0) -> Pose:
    _, fx, fy, (depth, _, _), _ = FURNITURE[place]
    return Pose.from_xyz_yaw(fx + depth / 2 + 0.55 - closer, fy + y, 0.0, math.pi)


def make_kb(believed: dict[str, str]) -> KnowledgeBase:
    """The grocery world of the tests: furniture, robot at the counter, a-priori item beliefs."""
    kb = KnowledgeBase()
    for name, (cls, x, y, size, levels) in FURNITURE.items():
        kb.add_furniture(name, cls, pose=Pose.from_xyz_yaw(x, y, 0.0, 0.0), size=size, levels=levels,
                         roles=ROLES[name])
    for item, place in believed.items():
        cls = class_of_id(item)
        kb.add_item(item, cls, size=SIZES[cls], mass=0.3, believed_at=place)
    kb.add_robot("robot_1", hand=HAND, base_pose=front_pose("counter_1"), time=0.0)
    return kb


@dataclass
class ScriptedExecutor:
    """Carries out actions on the real KB from a ground truth; ``fail`` scripts failures.

    ``fail[(action_name, item)]`` is a list of (Cause, objects) consumed one per attempt.
    ``on_action`` is called after each action (e.g. a customer ordering mid-run).
    """

    kb: KnowledgeBase
    truth: dict[str, Spot | None]
    fail: dict[tuple[str, str], list[tuple[Cause, tuple[str, ...]]]] = field(default_factory=dict)
    on_action: object = None
    log: list[Action] = field(default_factory=list)
    clock: float = 0.0

    def tick(self) -> float:
        self.clock += 1.0
        return self.clock

    def execute(self, action: Action) -> Outcome:
        self.log.append(action)
        outcome = self._run(action)
        if self.on_action is not None:
            self.on_action(self, action, outcome)
        return outcome

    def _run(self, action: Action) -> Outcome:
        key = (action.name, action.args[1] if action.name != "MoveBase" else action.args[2])
        if self.fail.get(key):
            cause, objects = self.fail[key].pop(0)
            return Outcome.failed(action, cause, f"scripted {cause.value}", objects=objects)
        return getattr(self, f"_{action.name}")(action, *action.args)

    def _MoveBase(self, action: Action, robot: str, _from: str, to: str) -> Outcome:
        if to in FURNITURE:
            pose = front_pose(to)
        else:  # close to the item: in front of its believed pose
            spot = self.truth.get(to)
            pose = front_pose(spot.place, spot.y, closer=0.15) if spot else self.kb.pose_of(to)
        self.kb.set_robot_base(pose, self.tick())
        return Outcome.ok(action)

    def _FindObj(self, action: Action, robot: str, item: str, place: str) -> Outcome:
        spot = self.truth.get(item)
        seen = self._perceive_all(place)
        if spot is None or spot.place != place or item not in seen:
            return Outcome.failed(action, Cause.NOT_FOUND, f"{item} not seen on {place}")
        return Outcome.ok(action)

    def _perceive_all(self, place: str) -> list[str]:
        """The camera sees every item truly on ``place`` (perception events into the KB)."""
        seen = []
        for item, spot in sorted(self.truth.items()):
            if spot is not None and spot.place == place:
                cls = class_of_id(item)
                self.kb.perceive(item, cls, world_pose(spot, SIZES[cls]), SIZES[cls], time=self.tick())
                seen.append(item)
        return seen

    def _PickObject(self, action: Action, robot: str, item: str, place: str) -> Outcome:
        self.truth[item] = None
        self.kb.grasped(item, HAND, self.tick())
        return Outcome.ok(action)

    def _ReleaseObject(self, action: Action, robot: str, item: str, place: str) -> Outcome:
        spot = self._free_spot(place)
        self.truth[item] = spot
        cls = class_of_id(item)
        self.kb.released(item, HAND, self.tick())
        self.kb.perceive(item, cls, world_pose(spot, SIZES[cls]), SIZES[cls], time=self.tick())
        return Outcome.ok(action)

    def _ReleaseAside(self, action: Action, robot: str, item: str, place: str, *_rest: str) -> Outcome:
        return self._ReleaseObject(action, robot, item, place)

    def _free_spot(self, place: str) -> Spot:
        taken = {(s.level, s.y) for s in self.truth.values() if s is not None and s.place == place}
        level = 0 if place == "counter_1" else 1
        for y in SLOTS:
            if (level, y) not in taken:
                return Spot(place, level, y)
        raise AssertionError(f"no free slot on {place}")


@pytest.fixture(params=ENGINES)
def engine(request) -> str:
    return request.param


_PLANNERS: dict[str, TaskPlanner] = {}


@pytest.fixture
def planner(engine) -> TaskPlanner:
    """One TaskPlanner per engine for the session (the domain is parsed once)."""
    if engine not in _PLANNERS:
        _PLANNERS[engine] = TaskPlanner("fulfillment", engine=engine, time_limit=20.0)
    return _PLANNERS[engine]
