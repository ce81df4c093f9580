"""The PDDL initial state, generated from knowledge-base queries only.

Every fact of the ``SymbolicState`` comes from a ``kb.ask`` answer (rules over the
metric world model, a-priori beliefs, told failure facts); nothing is written by
hand, so the planner always plans from what the robot currently believes.

Mapping (KB -> PDDL):

- ``individuals(cls="Robot"/"Furniture"/"Item")`` -> objects typed robot / place / item
- ``robot_at(R, F)`` -> ``(robot_at R F)``; told ``base_near(R, I)`` -> ``(robot_at R I)`` instead
  (the base stands close to item I, "moved closer to the target")
- ``empty_hand(H)`` -> ``(hand_empty R)``; ``grasped_by(I, H)`` -> ``(holding I)``
- ``located(I)`` and ``on_physical(I, F)`` -> ``(on I F)``, ``(located I F)`` (seen there: what a
  pick needs; FindObj makes only this true, never ``on``), ``(can_approach I)`` (the base may go
  close to it); every furniture -> ``(can_approach F)``; every furniture and item minus told
  ``base_blocked(R, T)`` (unless the base stands there) -> ``(approach_open T)``
- ``believed_at(I, F)`` minus told ``not_found(I, F)`` -> ``(candidate I F)``; when every
  believed place is ruled out (or there is none), the next furniture in search order is the
  candidate: where other instances of the class are stocked, then the storage (IV.D.1); then
  behind what may hide it there (below); then every other furniture by distance from the
  base (``_SearchOrder``), and behind what may hide it there: every furniture is searched
- still nowhere to look, "the item could be occluded by other objects": the first
  ``may_hide(X, I)`` (KB rule) at a ruled-out place, X not yet moved for I (told
  ``moved_for(X, I)``), at most ``max_uncover`` removals per item -> ``(candidate I F)``
  with X first in the way of I (``may_hide`` ranks them along the line of sight from where the
  robot looks): the plan moves X aside, then looks again (FindObj
  needs ``(next_in_way I I)``); the Task Manager retracts ``not_found(I, F)`` once X is moved
- told ``unmovable(X, R)`` (R tried to move X out of the way and could not): X is never a hider
  to move nor in an occlusion chain, like an item the gripper cannot hold
- ``occludes(O, I)`` -> occlusion chain ``(next_in_way O I)``, ``(then_in_way O next I)``;
  no occluder -> ``(next_in_way I I)`` (clear)
- an occlusion whose occluder O is located on another furniture than the item is stale
  (O was carried away): O is no longer in the way
- told ``emptied(I)`` (the ShakeOut skill saw I empty) -> ``(emptied I)``
- told ``hung_on(I, B)`` (HangOn saw I hang on B), I not held -> ``(hung_on I B)``
- furniture of the ontology class ``Dock`` -> ``(dock_at D)``; told ``docked(R, D)`` -> ``(docked R D)``
- ``empty_slot(F, L, S)`` -> ``(has_space F)``; where items in the way on F are set aside
  (``aside_places``; room is ``free_capacity``, greedy non-overlapping empty slots, none in a
  basket with an item ``heaped_over`` its rim): a Basket B beside F that the goal delivers
  nothing into -> ``(clear_into F B)``; else F itself, any free spot of it -> ``(clear_into F F)``;
  else a basket the goal delivers into, with room beyond what it still delivers there
- where a held item O can be set down aside: ``(release_from O F)`` with F where the items it
  occludes are (or ``believed_at(O, F)``) only while the base stands close to O (told
  ``base_near``: a held item cannot be approached), minus told ``no_release(T, F)`` (a release
  from T onto F failed); none of those left: ``(release_from F F)`` for every furniture (from its
  front). A pick in the plan adds ``(release_from O F)`` itself (PDDL effect)
"""

from __future__ import annotations

import math
from collections import defaultdict
from typing import Any

from core.errors import QueryError
from planners.space import SLOT_SIZE, aside_places, free_capacity  # noqa: F401 - SLOT_SIZE re-exported
from planners.task import SymbolicState

BASE_NEAR = "base_near"  # told by the TaskManager: robot's base stands close to an item
MOVED_FOR = "moved_for"  # told by the TaskManager: moved_for(X, I), X was moved aside to look for I
NO_RELEASE = "no_release"  # told by the TaskManager: no_release(T, F), releasing from base target T onto F failed
BASE_BLOCKED = "base_blocked"  # told by the TaskManager: base_blocked(R, T), the base cannot reach target T
EMPTIED = "emptied"  # told by the TMI's ShakeOut: emptied(I), I was seen empty -> (emptied I)
HUNG_ON = "hung_on"  # told by the TMI's HangOn: hung_on(I, B), I was seen hanging on B -> (hung_on I B)
DOCKED = "docked"  # told by the Dock action: docked(R, D), the charging contacts of D touch R's
DOCK_CLASS = "Dock"  # the ontology class of charging stations (ontology/knowplan.ttl)
#: told by the TaskManager: unmovable(X, R), robot R tried to move X (an item in the way of or
#: possibly hiding the goal's item) and could not, from where its base stands
UNMOVABLE = "unmovable"
#: removals of items that may hide a not-found item, per item, unless the caller says (the
#: Engine passes the TMI's ``TmiParams.max_hider_removals``)
DEFAULT_MAX_UNCOVER = 3


def _ask(kb: Any, predicate: str, *args: str) -> list[dict[str, str]]:
    return list(kb.ask(predicate, *args))


def _instances(kb: Any, cls: str) -> set[str]:
    """Individuals of ``cls`` (subclass closure); an ontology without ``cls`` has none.

    Why not ``ask("instance_of", x, cls)``: capitalised strings are variables in ``kb.ask``.
    """
    try:
        return set(kb.individuals(cls=cls))
    except QueryError:  # "Unknown class": the ontology has no such class
        return set()


def storage_places(kb: Any) -> list[str]:
    """Furniture the stock is kept in: told ``has_role(F, storage)`` (scene roles, Storage class)."""
    return kb.with_role("storage")


def symbolic_state(kb: Any, robot: str = "robot_1", *, mobile: bool = True,
                   max_uncover: int = DEFAULT_MAX_UNCOVER, unholdable: frozenset[str] | set[str] = frozenset(),
                   reserved: dict[str, int] | None = None) -> SymbolicState:
    """Fill a SymbolicState for ``robot`` from KB queries (see the module docstring).

    ``mobile``: the robot moves its base (MoveBase), so it stands at one place at a
    time; a fixed-base arm is at every furniture it reaches (a table and its basket).
    ``max_uncover``: how many items that may hide a not-found item are moved, per item.
    ``unholdable``: items the gripper cannot hold (too wide): never relocated out of the way;
    nor are the items told ``unmovable(X, robot)``.
    ``reserved``: place -> how many items the goal still sets down there (its room is kept for
    them: items in the way are set aside elsewhere).
    """
    state = SymbolicState()
    # an item this robot could not move out of the way is skipped like one it cannot hold:
    # another hider, another place, another approach (the lifecycle retracts it)
    unholdable = set(unholdable) | {a["X"] for a in told_answers(kb, UNMOVABLE, "X", robot)}
    places = sorted(kb.individuals(cls="Furniture"))
    items = sorted(kb.individuals(cls="Item"))
    state.add_object(robot, "robot", kb.class_of(robot) or "Robot")
    for place in places:
        state.add_object(place, "place", kb.class_of(place) or "")
    for item in items:
        state.add_object(item, "item", kb.class_of(item) or "")
    _robot_facts(kb, state, robot, places, items, mobile)
    hidden_by = _item_facts(kb, state, places, items, max_uncover, unholdable)
    _occlusion_facts(kb, state, items, hidden_by, unholdable)
    _space_facts(kb, state, places, reserved)
    _release_facts(kb, state, places, items)
    _blocked_targets(kb, state, robot, places, items)
    for answer in told_answers(kb, EMPTIED, "X"):   # told by the ShakeOut skill after looking
        if answer["X"] in items:
            state.add(EMPTIED, answer["X"])
    for answer in told_answers(kb, HUNG_ON, "I", "B"):   # told by HangOn after it saw the item hang
        if answer["I"] in items and answer["B"] in items and not state.holds("holding", answer["I"]):
            state.add(HUNG_ON, answer["I"], answer["B"])
    _dock_facts(kb, state, robot)
    return state


def _dock_facts(kb: Any, state: SymbolicState, robot: str) -> None:
    """``(dock_at D)`` for each furniture of the ontology class ``Dock``; ``(docked R D)`` while the
    KB holds the Dock action's told ``docked(R, D)`` (the power wiring retracts it once the base
    leaves the dock)."""
    for dock in sorted(_instances(kb, DOCK_CLASS)):
        state.add("dock_at", dock)
        state.facts.discard(("has_space", dock))  # a charging panel is no support to set items down on
    for answer in told_answers(kb, DOCKED, robot, "D"):
        state.add("docked", robot, answer["D"])


def start_target(robot: str) -> str:
    """The symbolic target of a base standing at no furniture and near no item. The hyphen
    keeps it out of the scene's namespace (scene ids are snake_case), so an item may be
    called ``robot_1_start`` without becoming the robot's own position."""
    return f"{robot}-start"


def told_answers(kb: Any, predicate: str, *args: str) -> list[dict[str, str]]:
    """Answers of a predicate only the Task Manager tells; none if never declared."""
    try:
        return _ask(kb, predicate, *args)
    except QueryError:  # "Unknown predicate": no Task Manager declared it
        return []


def _places_of(state: SymbolicState, item: str) -> set[str]:
    return {f[2] for f in state.facts if f[0] in ("on", "candidate") and f[1] == item}


def _shares_place(state: SymbolicState, occluder: str, where: set[str]) -> bool:
    """Whether ``occluder`` may still be in the way of an item at ``where``: either place is
    unknown, or they share a furniture."""
    there = _places_of(state, occluder)
    return not where or not there or bool(there & where)


def _release_facts(kb: Any, state: SymbolicState, places: list[str], items: list[str]) -> None:
    """Where a held occluder may be set down: back on its own furniture (Figure 19a).

    From close to the held item only while the base stands there: the item is in the hand,
    so no move can bring the base close to it again, and a release "from the item itself"
    that the base cannot stand at is no option. Only when no such release is left (or the
    base is elsewhere) may it go onto any furniture's front (storage, counter): otherwise
    the planner, which has no action costs, would as gladly carry an occluder to the counter.
    Items not held need nothing here: a pick in the plan adds ``(release_from O F)`` itself.
    """
    failed = {(a["T"], a["F"]) for a in told_answers(kb, NO_RELEASE, "T", "F")}
    robots = state.of_type("robot")
    stranded = False
    for item in items:
        if not state.holds("holding", item):
            continue
        near = any(state.holds("robot_at", robot, item) for robot in robots)
        origins = {a["F"] for a in _ask(kb, "believed_at", item, "F")}
        for answer in _ask(kb, "occludes", item, "T"):
            if answer["T"] != item:
                origins |= _places_of(state, answer["T"])
        viable = [place for place in sorted(origins & set(places)) if (item, place) not in failed] if near else []
        for place in viable:
            state.add("release_from", item, place)
        stranded |= not viable
    if stranded:
        for place in places:
            if (place, place) not in failed:
                state.add("release_from", place, place)


def _blocked_targets(kb: Any, state: SymbolicState, robot: str, places: list[str], items: list[str]) -> None:
    """Every base target is open unless told ``base_blocked`` (and the base is not there).

    ``approach_open`` is a fact of its own because a look (FindObj) makes ``can_approach``
    of the item it sees true again: a blocked target stays closed whatever is seen.
    """
    blocked = {a["T"] for a in told_answers(kb, BASE_BLOCKED, robot, "T")}
    for target in places + items:
        if target not in blocked or state.holds("robot_at", robot, target):
            state.add("approach_open", target)
        else:
            state.facts.discard(("can_approach", target))


def _robot_facts(kb: Any, state: SymbolicState, robot: str, places: list[str], items: list[str],
                 mobile: bool = True) -> None:
    near = [a["I"] for a in _ask(kb, BASE_NEAR, robot, "I") if a["I"] in items]
    if near:
        state.add("robot_at", robot, near[0])
    else:
        at = sorted(a["F"] for a in _ask(kb, "robot_at", robot, "F") if a["F"] in places)
        for place in at[:1] if mobile else at:
            state.add("robot_at", robot, place)
        if not at:  # in the aisle, at no furniture: a start pose the base can leave from
            start = start_target(robot)
            state.add_object(start, "target")
            state.add("robot_at", robot, start)
    held = [a["I"] for a in _ask(kb, "grasped_by", "I", "H") if a["I"] in items]
    for item in held:
        state.add("holding", item)
    if not held and _ask(kb, "empty_hand", "H"):
        state.add("hand_empty", robot)


def _item_facts(kb: Any, state: SymbolicState, places: list[str], items: list[str],
                max_uncover: int = DEFAULT_MAX_UNCOVER, unholdable: frozenset[str] | set[str] = frozenset()) -> dict[str, str]:
    """on / can_approach / candidate facts; returns {item: the item that may hide it}."""
    located = {a["I"] for a in _ask(kb, "located", "I")}
    for place in places:
        state.add("can_approach", place)
    for answer in _ask(kb, "on_physical", "I", "F"):
        if answer["I"] in located and answer["I"] in items and answer["F"] in places:
            state.add("on", answer["I"], answer["F"])
            state.add("located", answer["I"], answer["F"])
            state.add("can_approach", answer["I"])
        # an item seen standing on another item (learned stacking tasks: on_item in tabletop)
        if answer["I"] in located and answer["I"] in items and answer["F"] in items and answer["F"] in located:
            state.add("on_item", answer["I"], answer["F"])
    believed: dict[str, set[str]] = defaultdict(set)
    for answer in _ask(kb, "believed_at", "I", "F"):
        if answer["I"] in items and answer["F"] in places:
            believed[answer["I"]].add(answer["F"])
    ruled_out: dict[str, set[str]] = defaultdict(set)
    for answer in _ask(kb, "not_found", "I", "F"):
        ruled_out[answer["I"]].add(answer["F"])
    order = _SearchOrder(kb, state, places, believed)
    hidden_by: dict[str, str] = {}
    for item in items:
        if state.holds("holding", item) or any(state.holds("on", item, p) for p in places):
            continue  # held or located: nothing to search for
        open_places = believed[item] - ruled_out[item]
        for likely in (True, False):  # where it is likely, behind what may hide it there; then anywhere
            if not open_places:  # IV.D.1: "KM reasoned that the item could be in the storage"
                open_places = set(order.places(item, likely=likely)[:1])
            if not open_places:  # "KM inferred that the item could be occluded by other objects"
                seen_at = order.places(item, likely=likely, ruled_out=set())
                found = _hider(kb, state, item, seen_at, ruled_out[item], max_uncover, unholdable)
                if found:
                    hidden_by[item], place = found
                    open_places = {place}
        for place in sorted(open_places):
            state.add("candidate", item, place)
    return hidden_by


class _SearchOrder:
    """Where to look for an item not seen where it is believed: every furniture, ordered by
    belief, then where its class is stocked (another instance believed or seen there), then
    the storage (these are the *likely* places; behind what may hide it there comes next),
    then every other furniture by distance from the base. One place is offered to the
    planner at a time, so the robot looks in this order (the planner has no action costs)."""

    def __init__(self, kb: Any, state: SymbolicState, places: list[str], believed: dict[str, set[str]]):
        self.kb, self.state, self.all = kb, state, places
        self.believed = believed
        self.storage = set(storage_places(kb))
        self.distance = _distances_from_base(kb, state, places)
        self._ruled_out = {(a["I"], a["F"]) for a in _ask(kb, "not_found", "I", "F")}

    def places(self, item: str, *, likely: bool = False, ruled_out: set[str] | None = None) -> list[str]:
        """The furniture to look at for ``item``, best first, minus where it was not found;
        ``likely``: only where it is believed, its class stocked, or the storage."""
        if ruled_out is None:
            ruled_out = {place for (other, place) in self._ruled_out if other == item}
        cls = self.kb.class_of(item)
        stocked = {place for other in self.state.of_type("item") if other != item and self.kb.class_of(other) == cls
                   for place in self.believed[other] | _places_of(self.state, other)}
        rank = {place: (place not in self.believed[item], place not in stocked, place not in self.storage,
                        self.distance.get(place, 0.0), place) for place in self.all}
        chosen = [place for place in self.all if place not in ruled_out and not (likely and all(rank[place][:3]))]
        return sorted(chosen, key=rank.__getitem__)


def _distances_from_base(kb: Any, state: SymbolicState, places: list[str]) -> dict[str, float]:
    """Floor distance from the robot's base to each furniture's centre (0 when unknown)."""
    robots = state.of_type("robot")
    base = kb.pose_of(robots[0]) if robots else None
    if base is None:
        return {}
    distances = {}
    for place in places:
        pose = kb.pose_of(place)
        if pose is not None:
            distances[place] = math.hypot(pose.position[0] - base.position[0], pose.position[1] - base.position[1])
    return distances


def _hider(kb: Any, state: SymbolicState, item: str, places: list[str], ruled_out: set[str],
           max_uncover: int, unholdable: frozenset[str] | set[str] = frozenset()) -> tuple[str, str] | None:
    """(X, place): the best located X that may hide ``item`` at a ruled-out place, not moved yet.

    Bounded: each X is moved once for ``item`` (told ``moved_for``), at most ``max_uncover`` in all.
    """
    if max_uncover <= 0:
        return None
    moved = {a["X"] for a in told_answers(kb, MOVED_FOR, "X", item)}  # never declared: nothing moved yet
    if len(moved) >= max_uncover:
        return None
    for answer in _ask(kb, "may_hide", "X", item):
        hider = answer["X"]
        if hider in moved or hider == item or hider in unholdable:
            continue
        for place in places:  # a hider whose pose was forgotten (it slipped) is looked for again there
            if place in ruled_out and place in _places_of(state, hider):
                return hider, place
    return None


def _occlusion_facts(kb: Any, state: SymbolicState, items: list[str], hidden_by: dict[str, str] | None = None,
                     unholdable: frozenset[str] | set[str] = frozenset()) -> None:
    """Occluders of each item as a chain: relocate them one after the other, then pick.

    An item that may be hidden has its hider first in the chain (it is moved, then the
    item is looked for: FindObj needs the chain cleared as PickObject does). An occluder
    the gripper cannot hold stays out of the chain: the pick goes around it (another
    approach) or fails with the cause, rather than a relocation that cannot be.
    """
    occluders: dict[str, list[str]] = defaultdict(list)
    for answer in _ask(kb, "occludes", "O", "T"):
        if answer["O"] in unholdable:
            continue
        if answer["O"] in items and answer["T"] in items and answer["O"] != answer["T"]:
            occluders[answer["T"]].append(answer["O"])
    hidden_by = hidden_by or {}
    for item, blockers in occluders.items():  # an occluder carried to another furniture is out of the way
        where = _places_of(state, item)
        occluders[item] = [o for o in blockers if _shares_place(state, o, where)]
    for item in items:
        chain = sorted(set(occluders[item]) - {hidden_by.get(item)})
        if item in hidden_by:
            chain.insert(0, hidden_by[item])
        state.add("next_in_way", chain[0] if chain else item, item)
        for before, after in zip(chain, chain[1:] + [item]):
            state.add("then_in_way", before, after, item)


def _space_facts(kb: Any, state: SymbolicState, places: list[str], reserved: dict[str, int] | None = None) -> None:
    """``has_space`` where an empty slot is; ``clear_into P D``: where the items in the way on
    P are set aside (``aside_places``)."""
    reserved = reserved or {}
    baskets = sorted(_instances(kb, "Basket") & set(places))
    free = {place: free_capacity(kb, place) for place in places}
    for place in places:
        if free[place]:
            state.add("has_space", place)
    for place in places:
        for dest in aside_places(place, baskets, free, reserved):
            state.add("clear_into", place, dest)
