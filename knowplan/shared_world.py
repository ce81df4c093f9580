"""An Engine's link to the shared world-model store (``kb.store``): several robots, one
world model.

``link(engine)`` attaches the Engine's KB to its store as the scene's robot id (replaying
what the store holds: a restarted Engine resumes the world model, its clock running on
after the store's latest event) and syncs the KB with
what other robots wrote before each FindObj. ``claim_items(engine, goal)`` claims every
item a goal names in the store before the goal is queued, so two robots never plan to
pick the same item: the second is refused with ``ItemClaimed`` naming the robot that has
it; ``release_items`` drops them when the goal has ended. ``store_state`` is what the report's final state says of the store (outages included).
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

from core.errors import ItemClaimed
from kb.store import WorldStore, open_store  # noqa: F401 - the Engine opens its store through here

if TYPE_CHECKING:
    from knowplan.engine import Engine

#: the actions before which the KB reads what other robots wrote
SYNC_BEFORE = ("FindObj",)
_TOKEN = re.compile(r"[^\s()]+")


def link(engine: "Engine") -> int:
    """Attach ``engine.kb`` to ``engine.store``; returns how many stored events were replayed."""
    replayed = engine.store.attach(engine.kb, source=engine.scene.robot.id)
    if engine.store.latest_time is not None:
        # a restarted Engine's world starts at 0: its events must come after the store's last
        engine.world.continue_clock_after(engine.store.latest_time)

    def sync_before(action) -> None:
        if action.name in SYNC_BEFORE:
            engine.store.sync()

    engine.before_action_hooks.append(sync_before)
    return replayed


def link_or_close(engine: "Engine") -> int:
    """``link``; on any error (a store of another ontology) the Engine is closed, then it propagates."""
    try:
        return link(engine)
    except BaseException:
        engine.close()
        raise


def goal_items(engine: "Engine", goal: Any) -> list[str]:
    """The KB items a goal formula names (its other words are predicates, furniture, variables)."""
    if not isinstance(goal, str):
        return []
    known = set(engine.kb.individuals("Item"))
    return [word for word in dict.fromkeys(_TOKEN.findall(goal)) if word in known]


def claim_items(engine: "Engine", goal: Any) -> None:
    """Claim the goal's items for this robot; ItemClaimed when another robot holds a claim."""
    robot = engine.scene.robot.id
    for item in goal_items(engine, goal):
        holder = engine.store.claim(item)
        if holder != robot:
            raise ItemClaimed(f"goal {goal!r}: item {item!r} is claimed by robot {holder!r} in the store "
                              f"{engine.store.url}; this robot ({robot!r}) does not plan to pick it")


def release_items(engine: "Engine", finished: list[Any]) -> list[str]:
    """Drop this robot's claims of the items the ``finished`` goal reports named, except those
    a goal still queued or running names: a delivered (or given-up) item is free for another
    robot's later goal, e.g. its restocking. The released items."""
    wanted = {item for goal in engine.manager.pending_goals() for item in goal_items(engine, goal.formula)}
    released = []
    for report in finished:
        for item in goal_items(engine, report.goal.formula):
            if item not in wanted and item not in released:
                engine.store.release_claim(item)
                released.append(item)
    return released


def store_state(store: WorldStore | None) -> dict[str, Any]:
    """The report's record of the store: URL, records written, and every outage (gaps)."""
    if store is None:
        return {}
    return {"store": {"url": store.url, "source": store.source, "written": store.written,
                      "gaps": [dict(gap) for gap in store.gaps]}}
