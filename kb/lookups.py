"""Direct look-ups of the world model (no Prolog): poses, sizes, classes, events, hands.

A part of ``kb.knowledge_base.KnowledgeBase``: it reads the KB's ``WorldState`` under its
lock and the ontology (for class filters); the KB delegates its look-up methods here.
"""

from __future__ import annotations

from typing import Any

from core.errors import QueryError
from core.geometry import Pose
from kb.ontology import Ontology
from kb.world import WorldState


class KnowledgeLookups:
    """What the world model holds about one individual, read directly.

    Parameters
    ----------
    state:
        The KB's world model (read only here).
    ontology:
        The KB's ontology, for ``individuals(cls)``.
    """

    def __init__(self, state: WorldState, ontology: Ontology):
        self.state = state
        self.ontology = ontology

    def pose_of(self, id: str) -> Pose | None:
        """The believed pose (items), the a-priori pose (furniture), the base pose (robots); None if unknown."""
        with self.state.lock:
            return self.state.pose_of(id)

    def size_of(self, id: str) -> tuple[float, float, float]:
        """The believed size (latest perception) or the a-priori size."""
        with self.state.lock:
            individual = self.state.individual(id)
            if id in self.state.beliefs:
                return self.state.beliefs[id].size
            if individual.size is None:
                raise QueryError(f"The size of {id!r} is unknown (not given a priori, never perceived)")
            return individual.size

    def a_priori_size_of(self, id: str) -> tuple[float, float, float] | None:
        """The size the scene gave before any perception (noise-free), None if not given."""
        return self.state.individual(id).size

    def mass_of(self, id: str) -> float | None:
        """The a-priori mass (kg), None if not given."""
        return self.state.individual(id).mass

    def class_of(self, id: str) -> str:
        """The ontology class of ``id``."""
        return self.state.individual(id).cls

    def furniture_info(self, id: str) -> dict[str, Any]:
        """``{"pose": Pose, "size": (depth, width, height), "levels": [z, ...], "class": str}``."""
        individual = self.state.individual(id, "furniture")
        if individual.pose is None:
            raise QueryError(f"{id!r} is a {individual.cls}, not furniture")
        return {"pose": individual.pose, "size": individual.size, "levels": list(individual.levels), "class": individual.cls}

    def individuals(self, cls: str = "SpatialThing") -> list[str]:
        """Ids of the individuals whose class is ``cls`` or a subclass of it, in insertion order."""
        if cls not in self.ontology.parents:
            raise QueryError(f"Unknown class {cls!r}; known: {', '.join(self.ontology.classes)}")
        with self.state.lock:
            return [i.id for i in self.state.individuals.values() if self.ontology.is_subclass(i.cls, cls)]

    def events(self, id: str) -> list[dict[str, Any]]:
        """The history of ``id``: perceptions, grasps, releases, base motions, belief retractions."""
        with self.state.lock:
            return [event.to_dict() for event in self.state.individual(id).events]

    def belief(self, id: str) -> dict[str, Any] | None:
        """The current belief of ``id`` (pose, size, confidence, time) or None."""
        with self.state.lock:
            belief = self.state.beliefs.get(id)
            if belief is None:
                return None
            return {"pose": belief.pose, "size": belief.size, "confidence": belief.confidence, "time": belief.time}

    def hand_state(self, hand: str | None = None) -> dict[str, Any]:
        """``{"closed", "opening", "time", "holding"}`` of ``hand`` (default: the one hand)."""
        with self.state.lock:
            state = self.state.hands[self.state.only_hand(hand)]
            return {"closed": state.closed, "opening": state.opening, "time": state.time, "holding": state.holding}
