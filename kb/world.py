"""The world model: individuals, a-priori facts and timestamped events (Figure 6b).

Pure Python bookkeeping, held by one ``WorldState`` per KB; ``KnowledgeBase`` mirrors
every change into its Prolog module. The latest perception of an object is its belief
(what the rules see); every event stays in the history.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass, field
from typing import Any, Sequence

from core.errors import QueryError, SceneError
from core.geometry import Pose


@dataclass(frozen=True)
class Event:
    """One entry of an object's history; ``kind`` is an ontology Event class."""

    kind: str
    object: str
    time: float
    pose: Pose | None = None
    size: tuple[float, float, float] | None = None
    confidence: float | None = None
    hand: str | None = None

    def to_dict(self) -> dict[str, Any]:
        result: dict[str, Any] = {"type": self.kind, "object": self.object, "time": self.time}
        if self.pose is not None:
            result["pose"] = pose_to_dict(self.pose)
        if self.size is not None:
            result["size"] = list(self.size)
        if self.confidence is not None:
            result["confidence"] = self.confidence
        if self.hand is not None:
            result["hand"] = self.hand
        return result


@dataclass
class Belief:
    """The current pose belief of an object (from its latest perception)."""

    pose: Pose
    size: tuple[float, float, float]
    confidence: float
    time: float


@dataclass
class Individual:
    """An individual of the ABox with its a-priori knowledge."""

    id: str
    cls: str
    size: tuple[float, float, float] | None = None
    mass: float | None = None
    stocked_at: str | None = None
    pose: Pose | None = None            # furniture only (static, a priori)
    levels: tuple[float, ...] = ()      # furniture only
    hand: str | None = None             # robots only
    robot: str | None = None            # hands only
    events: list[Event] = field(default_factory=list)


@dataclass
class HandState:
    closed: bool = False
    opening: float = 0.0
    time: float = 0.0
    holding: str | None = None


class WorldState:
    """The Python side of one KB, shared by its parts (``KnowledgeBase``, ``KnowledgeLookups``,
    ``KnowledgeExport``): read or change it only while holding ``lock``.

    Attributes
    ----------
    lock:
        The process-wide Prolog lock (re-entrant): the state and its Prolog mirror change together.
    individuals:
        id -> ``Individual`` (a-priori knowledge and event history), in insertion order.
    beliefs:
        id -> ``Belief``: the latest pose belief of each located object.
    robot_base:
        robot id -> (base pose, time) from odometry.
    hands:
        hand id -> ``HandState``.
    told:
        name -> arity of the predicates that hold only when told (``TOLD_PREDICATES`` and declared ones).
    clock:
        The latest event time seen, in seconds (events without a time happen at it).
    version:
        Bumped by every change mirrored into Prolog, so a cache of a view can tell it is stale.
    listeners:
        Callables told of every recorded event (``record``), e.g. ``kb.store.WorldStore``.
    """

    def __init__(self, lock: threading.RLock, told: dict[str, int]):
        self.lock = lock
        self.individuals: dict[str, Individual] = {}
        self.beliefs: dict[str, Belief] = {}
        self.robot_base: dict[str, tuple[Pose, float]] = {}
        self.hands: dict[str, HandState] = {}
        self.told: dict[str, int] = dict(told)
        self.clock = 0.0
        self.version = 0
        #: called with (individual, event) after each event is recorded (kb.store mirrors them)
        self.listeners: list = []

    def record(self, individual: "Individual", event: Event) -> None:
        """Append ``event`` to ``individual``'s history and tell the listeners."""
        individual.events.append(event)
        for listener in list(self.listeners):
            listener(individual, event)

    def individual(self, id: str, what: str = "individual") -> Individual:
        """The individual ``id``; QueryError naming the known ids if there is none."""
        individual = self.individuals.get(id)
        if individual is None:
            known = ", ".join(list(self.individuals)[:20])
            raise QueryError(f"Unknown {what} {id!r}; known: {known}{' ...' if len(self.individuals) > 20 else ''}")
        return individual

    def check_new_ids(self, cls: str, *ids: str) -> None:
        """SceneError unless every id is unused (and they differ): ids are one namespace
        (robots, hands, furniture, items), and a second individual of an id would silently
        replace the first one's facts."""
        for index, id in enumerate(ids):
            existing = self.individuals.get(id)
            if existing is not None or id in ids[:index]:
                used = existing.cls if existing is not None else cls
                raise SceneError(f"id {id!r} is already used by a {used}; expected a new id for the {cls}")

    def only_robot(self, robot: str | None) -> str:
        """``robot`` if known; without a name, the one robot (QueryError unless exactly one)."""
        if robot is not None:
            self.individual(robot, "robot")
            return robot
        robots = [i.id for i in self.individuals.values() if i.cls == "Robot"]
        if len(robots) != 1:
            raise QueryError(f"Name the robot: expected exactly one robot in the KB, found {robots}")
        return robots[0]

    def only_hand(self, hand: str | None) -> str:
        """``hand`` if known; without a name, the one hand (QueryError unless exactly one)."""
        if hand is not None:
            if hand not in self.hands:
                raise QueryError(f"Unknown hand {hand!r}; known: {', '.join(self.hands)}")
            return hand
        if len(self.hands) != 1:
            raise QueryError(f"Name the hand: expected exactly one hand in the KB, found {list(self.hands)}")
        return next(iter(self.hands))

    def pose_of(self, id: str) -> Pose | None:
        """The believed pose (items), the a-priori pose (furniture), the base pose (robots); None if unknown."""
        individual = self.individual(id)
        if id in self.beliefs:
            return self.beliefs[id].pose
        if individual.pose is not None:
            return individual.pose
        if id in self.robot_base:
            return self.robot_base[id][0]
        return None


def pose_to_dict(pose: Pose) -> dict[str, Any]:
    return {"position": [round(v, 6) for v in pose.position], "yaw": round(pose.yaw, 6),
            "orientation": [round(v, 6) for v in pose.orientation]}


def check_id(value: Any, what: str) -> str:
    """Ids are non-empty strings without control characters (they would break the answer encoding)."""
    if not isinstance(value, str) or not value:
        raise SceneError(f"{what}: expected a non-empty string id, got {value!r}")
    if any(ord(ch) < 32 or ord(ch) == 127 for ch in value):
        raise SceneError(f"{what} {value!r}: ids may not contain control characters")
    return value


def check_size(value: Any, what: str) -> tuple[float, float, float]:
    try:
        size = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        size = ()
    if len(size) != 3 or not all(math.isfinite(v) and v > 0 for v in size):
        raise SceneError(f"{what}: expected 3 positive numbers (depth/sx, width/sy, height/sz), got {value!r}")
    return size  # type: ignore[return-value]


def check_pose(value: Any, what: str) -> Pose:
    if not isinstance(value, Pose):
        raise SceneError(f"{what}: expected a core.geometry.Pose, got {type(value).__name__}")
    if not all(math.isfinite(v) for v in value.position):
        raise SceneError(f"{what}: pose position must be finite, got {value.position}")
    return value


def check_levels(value: Sequence[Any], height: float, what: str) -> tuple[float, ...]:
    try:
        levels = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise SceneError(f"{what}: levels: expected a list of heights, got {value!r}") from None
    if any(b <= a for a, b in zip(levels, levels[1:])) or any(v < 0 or v > height + 1e-9 for v in levels):
        raise SceneError(f"{what}: levels: expected increasing heights within 0..{height}, got {list(value)}")
    return levels


def check_time(value: Any, what: str) -> float:
    try:
        time = float(value)
    except (TypeError, ValueError):
        raise SceneError(f"{what}: expected a time in seconds, got {value!r}") from None
    if not math.isfinite(time):
        raise SceneError(f"{what}: expected a finite time, got {value!r}")
    return time
