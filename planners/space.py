"""Room on a place, as the Task Manager's state counts it: how many items fit on a place at
once (``free_capacity``, from the KB's ``empty_slot/3`` and ``heaped_over/2``), and where the
items in the way are set aside (``aside_places``). See ``planners.state`` (``clear_into``)."""

from __future__ import annotations

import math
from typing import Any

SLOT_SIZE = (0.1, 0.1, 0.2)  # footprint asked of empty_slot/3: fits the grocery items

__all__ = ["SLOT_SIZE", "aside_places", "free_capacity"]


def _ask(kb: Any, predicate: str, *args) -> list[dict[str, Any]]:
    return list(kb.ask(predicate, *args))


def aside_places(place: str, baskets: list[str], free: dict[str, int], reserved: dict[str, int]) -> list[str]:
    """Where the items in the way on ``place`` are set aside, the first kind that has room:
    a basket beside it that the goal delivers nothing into; else ``place`` itself (any free
    spot of the same furniture, with room beyond its own reserve); else a basket the goal
    delivers into, while it has room beyond that (``reserved``: place -> goal items not yet
    set down there). An item moved only because it is in the way never fills the delivery
    target while another place has room (tabletop 1107: two set-asides filled a 5 cm deep
    tote, one on the other's top, and the goal's item fell off the heap to the floor)."""
    def spare(p: str) -> bool:
        return free.get(p, 0) > reserved.get(p, 0)

    others = [b for b in baskets if b != place]
    for kind in ([b for b in others if not reserved.get(b) and spare(b)],
                 [place] if spare(place) else [],
                 [b for b in others if reserved.get(b) and spare(b)]):
        if kind:
            return kind
    return []


def free_capacity(kb: Any, place: str, size: tuple[float, float, float] = SLOT_SIZE) -> int:
    """How many items of ``size`` fit on ``place`` at once: the KB's empty slots (``empty_slot/3``,
    the believed items' footprints kept clear), taken greedily so that no two overlap. A basket
    with an item heaped over its rim (``heaped_over/2``: it rests on what lies inside) has none:
    a drop there lands on the heap, whatever the floor's footprints leave."""
    if _ask(kb, "heaped_over", "A", place):
        return 0
    answers = [a["S"] for a in _ask(kb, "empty_slot", place, list(size), "S") if "S" in a]
    pose = kb.pose_of(place)
    yaw = pose.yaw if pose is not None else 0.0
    c, s = math.cos(yaw), math.sin(yaw)
    taken: list[tuple[float, float, float]] = []
    for x, y, z in answers:
        local = (c * x + s * y, -s * x + c * y, z)
        if all(abs(local[2] - t[2]) > 1e-3 or abs(local[0] - t[0]) >= size[0] or abs(local[1] - t[1]) >= size[1]
               for t in taken):
            taken.append(local)
    return len(taken)
