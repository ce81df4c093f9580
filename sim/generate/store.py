"""``generate_store``: a random small store (a home counter, display and storage shelves,
items) with orders set up in known situations (``SITUATIONS``).

The situations and how each is set up:

- ``plain``: a front-row item on a level 0.6-1.25 m high, believed where it stands.
- ``occluded``: a back-row item on such a level, right behind a taller graspable item.
- ``wrong_belief``: a front-row item on such a level, believed at another shelf.
- ``no_belief``: a front-row item on such a level, ``believed_at: null``.
- ``too_wide``: a front-row item on such a level, at least 0.085 m wide from every side
  (the gripper holds 0.076 m): not achievable, the cause is ``NO_GRASP``.
- ``unreachable``: an item against the back of a lowest level at most 0.43 m high under a
  board at most 0.33 m above, with the front row around it empty: the Panda's forearm
  meets the board above; not achievable, the cause is ``OUT_OF_REACH``.

Ordered items' classes are unique in their world (no other item has them): an order by
class then names the same item as the benchmark's order by id.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from sim.generate.common import (
    CAUSES, HEIGHT_M, SITUATIONS, Catalogue, GeneratedWorld, GeneratorError, Names, Order, base_ontology,
    build_world, declared_class, item_leaf_classes, make_rng, rounded,
)
from sim.generate.layout import place_all
from sim.generate.shelves import BOARD_M, DEPTH_M, LOW_LEVEL_M, ShelfPlan, make_shelf

#: levels whose front row the arm reaches comfortably (the ordered items stand there)
REACH_LEVEL_M = (0.6, 1.25)
#: the robot starts this far in front of its home's front face, facing it
START_STANDOFF_M = 0.6
OCCLUDED_HEIGHT_M = (0.08, 0.14)
#: an occluder is at least this much taller than what it hides
OCCLUDER_TALLER_M = 0.05
UNREACHABLE_HEIGHT_M = (0.08, 0.14)
#: ordered items stand at least this far (slot centre) from a shelf's side boards
SIDE_CLEARANCE_M = 0.12


class _Store:
    """The world being built: its generator, names, shelves and item classes."""

    def __init__(self, rng: np.random.Generator, names: Names, shelves: list[ShelfPlan], catalogue: Catalogue):
        self.rng, self.names, self.shelves, self.catalogue = rng, names, shelves, catalogue

    def pick(self, ok: Callable[[ShelfPlan, int, int], bool]) -> tuple[ShelfPlan, int, int] | None:
        """A random (shelf, level, slot) that ``ok`` accepts, or None."""
        candidates = [(shelf, level, slot) for shelf in self.shelves for level in range(len(shelf.levels))
                      for slot in range(len(shelf.slots)) if ok(shelf, level, slot)]
        if not candidates:
            return None
        return candidates[int(self.rng.integers(len(candidates)))]

    def reachable_front(self, shelf: ShelfPlan, level: int, slot: int) -> bool:
        """A free front slot on a level in reach, clear of the sides (the hand needs room)."""
        inner = shelf.entry["size"][1] / 2 - BOARD_M - SIDE_CLEARANCE_M
        return (REACH_LEVEL_M[0] <= shelf.levels[level] <= REACH_LEVEL_M[1] and shelf.free(level, "front", slot)
                and abs(shelf.slots[slot]) <= inner)

    def place(self, shelf: ShelfPlan, level: int, row: str, slot: int, kind, **believed) -> str:
        item_id = self.names.item(kind.cls)
        shelf.put(level, row, slot, kind.entry(item_id, shelf.placement(level, row, slot), **believed))
        return item_id


# ------------------------------------------------------------------ situations
def _front_order(store: _Store, situation: str, *, too_wide: bool = False, believed=...) -> Order | None:
    spot = store.pick(store.reachable_front)
    if spot is None:
        return None
    shelf, level, slot = spot
    kind = store.catalogue.fresh(height=(HEIGHT_M[0], min(HEIGHT_M[1], shelf.headroom(level))), too_wide=too_wide)
    if kind is None:
        return None
    if callable(believed):
        believed = believed(shelf)
    options = {} if believed is ... else {"believed_at": believed}
    item = store.place(shelf, level, "front", slot, kind, **options)
    return Order(item, situation, situation not in CAUSES, CAUSES.get(situation))


def _plain(store: _Store) -> Order | None:
    return _front_order(store, "plain")


def _too_wide(store: _Store) -> Order | None:
    return _front_order(store, "too_wide", too_wide=True)


def _no_belief(store: _Store) -> Order | None:
    return _front_order(store, "no_belief", believed=None)


def _wrong_belief(store: _Store) -> Order | None:
    def elsewhere(shelf: ShelfPlan) -> str:
        others = [s.id for s in store.shelves if s is not shelf]
        return others[int(store.rng.integers(len(others)))]

    if len(store.shelves) < 2:
        return None
    return _front_order(store, "wrong_belief", believed=elsewhere)


def _occluded(store: _Store) -> Order | None:
    def ok(shelf, level, slot):
        return (store.reachable_front(shelf, level, slot) and shelf.free(level, "back", slot)
                and shelf.headroom(level) >= OCCLUDED_HEIGHT_M[0] + OCCLUDER_TALLER_M)

    spot = store.pick(ok)
    if spot is None:
        return None
    shelf, level, slot = spot
    top = min(HEIGHT_M[1], shelf.headroom(level))
    target = store.catalogue.fresh(height=(OCCLUDED_HEIGHT_M[0], min(OCCLUDED_HEIGHT_M[1], top - OCCLUDER_TALLER_M)))
    if target is None:
        return None
    occluder = store.catalogue.fresh(height=(target.size[2] + OCCLUDER_TALLER_M, top))
    if occluder is None:
        return None
    store.catalogue.fillers.add(occluder.cls)
    item = store.place(shelf, level, "back", slot, target)
    store.place(shelf, level, "front", slot, occluder)
    return Order(item, "occluded", True)


def _unreachable(store: _Store) -> Order | None:
    def ok(shelf, level, slot):
        return (level == 0 and len(shelf.levels) > 1 and shelf.levels[0] <= LOW_LEVEL_M
                and shelf.free(0, "back", slot) and all(shelf.free(0, "front", s) or not 0 <= s < len(shelf.slots)
                                                        for s in (slot - 1, slot, slot + 1)))

    spot = store.pick(ok)
    if spot is None:
        return None
    shelf, _, slot = spot
    kind = store.catalogue.fresh(height=(UNREACHABLE_HEIGHT_M[0], min(UNREACHABLE_HEIGHT_M[1], shelf.headroom(0))))
    if kind is None:
        return None
    shelf.blocked |= {(0, "front", s) for s in (slot - 1, slot, slot + 1)}
    item = store.place(shelf, 0, "back", slot, kind)
    # against the back board rather than in the back row: a grasp there is deeper still
    shelf.items[(0, "back", slot)]["placement"]["offset"][0] = rounded(-(DEPTH_M / 2 - BOARD_M) + kind.size[0] / 2
                                                                      + 0.005)
    return Order(item, "unreachable", False, CAUSES["unreachable"])


SETUPS: dict[str, Callable[[_Store], Order | None]] = {
    "plain": _plain, "occluded": _occluded, "wrong_belief": _wrong_belief, "no_belief": _no_belief,
    "too_wide": _too_wide, "unreachable": _unreachable,
}


# ------------------------------------------------------------------ the world
def generate_store(seed: int, *, displays: tuple[int, int] = (1, 3), storages: tuple[int, int] = (0, 2),
                   orders: tuple[int, int] = (1, 3), situations: tuple[str, ...] = SITUATIONS,
                   room_m: float = 7.0, declared_class_probability: float = 0.5,
                   fill_front: float = 0.35, fill_back: float = 0.25, max_items: int = 24) -> GeneratedWorld:
    """A random store from ``seed``: the same seed gives the same world.

    Parameters (keyword-only; ranges are inclusive (low, high)):
    displays, storages: how many display / storage shelves; orders: how many orders, each
    in a different situation drawn from ``situations``; room_m: side of the square room;
    declared_class_probability: how often the scene declares a class under Food;
    fill_front, fill_back: the chance that a free front / back slot holds an unordered item;
    max_items: at most this many items in all (each costs the engine perception and KB work).

    Raises ``GeneratorError`` for options no world satisfies.
    """
    _check_options(displays, storages, orders, situations)
    rng = make_rng(seed)
    names = Names(rng)
    chosen = [str(s) for s in rng.choice(list(situations), int(rng.integers(orders[0], orders[1] + 1)),
                                         replace=False)]
    home = _home(rng, names)
    shelves = _shelves(rng, names, displays, storages, need_two="wrong_belief" in chosen,
                       low_first="unreachable" in chosen)
    spots = place_all(rng, [tuple(home["size"][:2])] + [tuple(s.entry["size"][:2]) for s in shelves], room_m=room_m)
    home["pose"] = spots[0].pose()
    for shelf, spot in zip(shelves, spots[1:]):
        shelf.entry["pose"] = spot.pose()
    classes = {}
    if rng.random() < declared_class_probability:
        classes[declared_class(rng, base_ontology())] = "Food"
    store = _Store(rng, names, shelves, Catalogue(rng, item_leaf_classes(classes)))
    made = [order for order in (SETUPS[s](store) for s in chosen) if order is not None]
    if not made:
        made = [order for order in (_plain(store),) if order is not None]
    _fill(store, fill_front, fill_back, max_items - len(made) - sum(o.situation == "occluded" for o in made))
    data = _scene_data(seed, home, shelves, classes, spots[0])
    return build_world(seed, "store", data, made, home["id"])


def _check_options(displays, storages, orders, situations) -> None:
    for name, (low, high), least in (("displays", displays, 1), ("storages", storages, 0), ("orders", orders, 1)):
        if not least <= low <= high:
            raise GeneratorError(f"{name}: expected (low, high) with {least} <= low <= high, got {(low, high)!r}")
    unknown = [s for s in situations if s not in SITUATIONS]
    if unknown or not situations:
        raise GeneratorError(f"situations: expected some of {', '.join(SITUATIONS)}, got {list(situations)!r}")
    if orders[1] > len(set(situations)):
        raise GeneratorError(f"orders: at most {len(set(situations))} (one per situation), got {orders!r}")


def _classes_for(role: str, base: str) -> list[str]:
    """Furniture classes under ``base`` whose ontology role is ``role`` or none (the scene
    declares the role anyway)."""
    ontology = base_ontology()
    return [c for c in ontology.subclasses(base) if ontology.default_roles(c) <= {role}]


def _home(rng: np.random.Generator, names: Names) -> dict:
    classes = _classes_for("home", "Counter")
    height = rounded(rng.uniform(0.72, 0.90), 2)
    return {"id": names.furniture("home"), "cls": str(rng.choice(classes)), "roles": ["home"], "pose": None,
            "size": [rounded(rng.uniform(0.5, 0.7), 2), rounded(rng.uniform(0.9, 1.4), 2), height],
            "levels": [height], "colour": [rounded(v, 2) for v in rng.uniform(0.3, 0.7, 3)]}


def _shelves(rng, names, displays, storages, *, need_two: bool, low_first: bool) -> list[ShelfPlan]:
    count_d = int(rng.integers(displays[0], displays[1] + 1))
    count_s = int(rng.integers(storages[0], storages[1] + 1))
    if need_two and count_d + count_s < 2:
        count_s, count_d = (1, count_d) if storages[1] >= 1 else (0, min(2, displays[1]))
    shelves = []
    for index, role in enumerate(["display"] * count_d + ["storage"] * count_s):
        classes = _classes_for(role, "Shelf")
        shelves.append(make_shelf(rng, names.furniture(role), str(rng.choice(classes)), role,
                                  low_first=low_first and index == 0))
    return shelves


def _fill(store: _Store, fill_front: float, fill_back: float, budget: int) -> None:
    """Unordered items in free slots, visited in a random order until ``budget`` is spent;
    never a back row on a lowest level (out of the arm's reach)."""
    spots = [(shelf, level, row, slot) for shelf in store.shelves for level in range(len(shelf.levels))
             for row in ("front", "back") for slot in range(len(shelf.slots)) if not (row == "back" and level == 0)]
    for index in store.rng.permutation(len(spots)):
        shelf, level, row, slot = spots[int(index)]
        chance = fill_front if row == "front" else fill_back
        if budget <= 0:
            return
        if not shelf.free(level, row, slot) or store.rng.random() >= chance:
            continue
        kind = store.catalogue.filler(shelf.headroom(level))
        if kind is not None:
            store.place(shelf, level, row, slot, kind)
            budget -= 1


def _scene_data(seed: int, home: dict, shelves: list[ShelfPlan], classes: dict, home_spot) -> dict:
    depth = home["size"][0]
    c, s = np.cos(home_spot.yaw), np.sin(home_spot.yaw)
    standoff = depth / 2 + START_STANDOFF_M
    base = {"x": rounded(home_spot.x + c * standoff), "y": rounded(home_spot.y + s * standoff),
            "yaw": round(float(np.arctan2(-s, -c)), 7)}
    items = [entry for shelf in shelves for _, entry in sorted(shelf.items.items(), key=lambda kv: kv[0])]
    data = {
        "name": f"generated_store_{seed}",
        "description": f"Generated by sim.generate.generate_store({seed}): {home['id']} (home), "
                       + ", ".join(f"{s.id} ({s.role})" for s in shelves) + ".",
        "robot": {"model": "mobile_panda", "id": "robot_1", "base": base},
        "cameras": {"overview": {"eye": [6.0, 6.0, 5.0], "target": [0.0, 0.0, 0.5], "fov": 60,
                                 "width": 640, "height": 480}},
        "furniture": [home] + [shelf.entry for shelf in shelves],
        "items": items,
    }
    if classes:
        data["classes"] = {name: {"parent": parent} for name, parent in classes.items()}
    return data
