"""Direct look-ups of the world model (no Prolog): poses, sizes, classes, events, hands.

A mixin of ``kb.knowledge_base.KnowledgeBase``: it reads the KB's individuals, beliefs,
robot bases and hands under the KB's lock.
"""

from __future__ import annotations

from typing import Any

from core.errors import QueryError
from core.geometry import Pose


class KnowledgeLookups:
    """What the world model holds about one individual, read directly."""

    def pose_of(self, id: str) -> Pose | None:
        """The believed pose (items), the a-priori pose (furniture), the base pose (robots); None if unknown."""
        with self._lock:
            individual = self._individual(id)
            if id in self._beliefs:
                return self._beliefs[id].pose
            if individual.pose is not None:
                return individual.pose
            if id in self._robot_base:
                return self._robot_base[id][0]
            return None

    def size_of(self, id: str) -> tuple[float, float, float]:
        """The believed size (latest perception) or the a-priori size."""
        with self._lock:
            individual = self._individual(id)
            if id in self._beliefs:
                return self._beliefs[id].size
            if individual.size is None:
                raise QueryError(f"The size of {id!r} is unknown (not given a priori, never perceived)")
            return individual.size

    def a_priori_size_of(self, id: str) -> tuple[float, float, float] | None:
        """The size the scene gave before any perception (noise-free), None if not given."""
        return self._individual(id).size

    def mass_of(self, id: str) -> float | None:
        return self._individual(id).mass

    def class_of(self, id: str) -> str:
        return self._individual(id).cls

    def furniture_info(self, id: str) -> dict[str, Any]:
        """``{"pose": Pose, "size": (depth, width, height), "levels": [z, ...], "class": str}``."""
        individual = self._individual(id, "furniture")
        if individual.pose is None:
            raise QueryError(f"{id!r} is a {individual.cls}, not furniture")
        return {"pose": individual.pose, "size": individual.size, "levels": list(individual.levels), "class": individual.cls}

    def individuals(self, cls: str = "SpatialThing") -> list[str]:
        """Ids of the individuals whose class is ``cls`` or a subclass of it, in insertion order."""
        if cls not in self.ontology.parents:
            raise QueryError(f"Unknown class {cls!r}; known: {', '.join(self.ontology.classes)}")
        with self._lock:
            return [i.id for i in self._individuals.values() if self.ontology.is_subclass(i.cls, cls)]

    def events(self, id: str) -> list[dict[str, Any]]:
        """The history of ``id``: perceptions, grasps, releases, base motions, belief retractions."""
        with self._lock:
            return [event.to_dict() for event in self._individual(id).events]

    def belief(self, id: str) -> dict[str, Any] | None:
        """The current belief of ``id`` (pose, size, confidence, time) or None."""
        with self._lock:
            belief = self._beliefs.get(id)
            if belief is None:
                return None
            return {"pose": belief.pose, "size": belief.size, "confidence": belief.confidence, "time": belief.time}

    def hand_state(self, hand: str | None = None) -> dict[str, Any]:
        with self._lock:
            state = self._hands[self._only_hand(hand)]
            return {"closed": state.closed, "opening": state.opening, "time": state.time, "holding": state.holding}
