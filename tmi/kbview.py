"""What the TMI reads from and tells the knowledge base, checked once at construction.

A belief the KB does not have (an item never perceived, an id it does not know) is an
ordinary answer here (``None`` / no answers); any other error of the KB is a real error
and propagates. A KB that lacks a method the TMI needs is refused when the executor is
built, not skipped silently at run time.
"""

from __future__ import annotations

from typing import Any

from core.errors import BackendError, QueryError
from core.geometry import Pose

__all__ = ["KbView", "REQUIRED_KB_METHODS"]

#: the knowledge-base methods the TMI calls (``kb.KnowledgeBase`` has them all)
REQUIRED_KB_METHODS = (
    "ask", "pose_of", "size_of", "a_priori_size_of", "individuals", "furniture_info", "hand_state",
    "perceive", "forget_pose", "grasped", "released", "set_hand", "set_robot_base",
)


class KbView:
    """The KB as the TMI uses it: look-ups that answer ``None`` for no belief, and events."""

    def __init__(self, kb):
        missing = [m for m in REQUIRED_KB_METHODS if not callable(getattr(kb, m, None))]
        if missing:
            raise BackendError(f"knowledge base {type(kb).__name__}: the TMI needs the methods {', '.join(missing)}")
        self.kb = kb

    # ------------------------------------------------------------ look-ups
    def pose(self, individual: str) -> Pose | None:
        """The believed pose, or None when the KB believes none (or does not know the id)."""
        try:
            return self.kb.pose_of(individual)
        except QueryError:
            return None

    def size(self, individual: str) -> tuple[float, float, float] | None:
        try:
            return tuple(float(v) for v in self.kb.size_of(individual))
        except QueryError:
            return None

    def a_priori_size(self, individual: str) -> tuple[float, float, float] | None:
        """The size known before perception (the scene's), None when not given or unknown."""
        try:
            size = self.kb.a_priori_size_of(individual)
        except QueryError:
            return None
        return None if size is None else tuple(float(v) for v in size)

    def ask(self, predicate: str, *args: Any) -> list[dict[str, Any]]:
        return self.kb.ask(predicate, *args)

    def individuals(self, cls: str) -> list[str]:
        return sorted(self.kb.individuals(cls))

    def furniture_class(self, individual: str) -> str:
        """The furniture's class, or "" when ``individual`` is not furniture."""
        try:
            return str(self.kb.furniture_info(individual).get("class", ""))
        except QueryError:
            return ""

    def is_a(self, cls: str, base: str) -> bool:
        """Whether class ``cls`` is ``base`` or one of its subclasses (the ontology decides)."""
        if cls == base:
            return True
        ontology = getattr(self.kb, "ontology", None)
        is_subclass = getattr(ontology, "is_subclass", None)
        return bool(cls and is_subclass is not None and is_subclass(cls, base))

    def hand_holding(self) -> str | None:
        return (self.kb.hand_state() or {}).get("holding")

    def believed_grasped(self, item: str) -> bool:
        return bool(self.kb.ask("grasped_by", item, "H"))

    # ------------------------------------------------------------ events
    def perceived(self, id: str, cls: str, pose: Pose, size, confidence: float, time: float) -> None:
        self.kb.perceive(id, cls, pose, tuple(size), float(confidence), float(time))

    def forget_pose(self, item: str, time: float) -> None:
        self.kb.forget_pose(item, time)

    def grasped(self, item: str, hand: str, time: float) -> None:
        self.kb.grasped(item, hand, time)

    def released(self, item: str, hand: str, time: float, *, pose: Pose | None = None) -> None:
        if pose is None:
            self.kb.released(item, hand, time)
        else:
            self.kb.released(item, hand, time, pose=pose)

    def set_hand(self, closed: bool, opening: float, time: float) -> None:
        self.kb.set_hand(closed, float(opening), time)

    def set_robot_base(self, pose: Pose, time: float) -> None:
        self.kb.set_robot_base(pose, time)

    def tell_fact(self, predicate: str, *args: str) -> None:
        """Tell a fact the TMI observed that no rule computes (declared on first use), e.g.
        ``emptied(bag_1)`` after ShakeOut saw the container empty."""
        self.kb.declare_told(predicate, len(args))
        self.kb.tell(predicate, *args)
