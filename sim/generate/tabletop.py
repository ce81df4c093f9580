"""``generate_tabletop``: a fixed Panda at a cluttered table, a Basket home beside it.

As in ``tabletop_clutter.yaml`` the table has yaw pi (its front, local +x, faces the robot
at the origin) and items stand in three rows: front (local x +0.15, near the robot),
middle (0.0) and back (-0.16). Each ordered item stands in the back row near the middle:

- ``plain``: nothing in front of it; achievable.
- ``occluded``: a taller item right in front of it in the middle row, and half the time
  one more in the front row (an occlusion chain of 2); achievable (move them to the basket).
- ``too_wide``: nothing in front of it, at least 0.085 m wide from every side; not
  achievable, the cause is ``NO_GRASP``.

5-10 items in all; ordered items' classes are unique in their world.
"""

from __future__ import annotations

import math

import numpy as np

from sim.generate.common import (
    CAUSES, Catalogue, GeneratedWorld, GeneratorError, Names, Order, base_ontology, build_world,
    declared_class, item_leaf_classes, make_rng, rounded,
)

TABLETOP_SITUATIONS = ("plain", "occluded", "too_wide")
ROWS = {"front": 0.15, "middle": 0.0, "back": -0.16}
SLOT_GAP_M = (0.16, 0.18)
#: boxes at most this deep, so the rows (0.15 m apart) never touch
MAX_DEPTH_M = 0.12
TABLE_DEPTH_M = 0.5
#: ordered items stand in the back row at most this far (local y) from the table's middle
TARGET_Y_M = 0.17
TARGET_HEIGHT_M = (0.08, 0.13)
OCCLUDER_TALLER_M = 0.05
MAX_HEIGHT_M = 0.24


def generate_tabletop(seed: int, *, items: tuple[int, int] = (5, 10), orders: tuple[int, int] = (1, 2),
                      situations: tuple[str, ...] = TABLETOP_SITUATIONS,
                      declared_class_probability: float = 0.3) -> GeneratedWorld:
    """A random tabletop from ``seed`` (the same seed gives the same world).

    Parameters (keyword-only; ranges inclusive): items: how many items in all; orders:
    how many orders, each in a different situation of ``situations``;
    declared_class_probability: how often the scene declares a class under Food.
    """
    _check_options(items, orders, situations)
    rng = make_rng(seed)
    names = Names(rng)
    chosen = [str(s) for s in rng.choice(list(situations), int(rng.integers(orders[0], orders[1] + 1)),
                                         replace=False)]
    table, basket = _table(rng, names), _basket(rng, names)
    basket["pose"]["x"] = rounded(rng.uniform(0.04, 0.08), 2)
    table["pose"]["x"] = rounded(basket["pose"]["x"] + rng.uniform(0.48, 0.52), 2)
    slots = _slots(rng, table["size"][1])
    classes = {}
    if rng.random() < declared_class_probability:
        classes[declared_class(rng, base_ontology())] = "Food"
    catalogue = Catalogue(rng, item_leaf_classes(classes), max_depth_m=MAX_DEPTH_M)
    grid: dict[tuple[str, int], dict] = {}
    made = _set_up(rng, names, catalogue, grid, table, slots, chosen)
    total = int(rng.integers(items[0], items[1] + 1))
    _fill(rng, names, catalogue, grid, table, slots, total - len(grid), reserved=_reserved(made, grid, slots))
    data = _scene_data(seed, table, basket, grid, classes)
    return build_world(seed, "tabletop", data, made, basket["id"])


def _check_options(items, orders, situations) -> None:
    if not 1 <= orders[0] <= orders[1] <= len(set(situations)):
        raise GeneratorError(f"orders: expected 1 <= low <= high <= {len(set(situations))}, got {orders!r}")
    if not 3 <= items[0] <= items[1] <= 14:
        raise GeneratorError(f"items: expected (low, high) with 3 <= low <= high <= 14, got {items!r}")
    unknown = [s for s in situations if s not in TABLETOP_SITUATIONS]
    if unknown or not situations:
        raise GeneratorError(f"situations: expected some of {', '.join(TABLETOP_SITUATIONS)}, got {list(situations)!r}")


def _table(rng, names: Names) -> dict:
    ontology = base_ontology()
    classes = [c for c in ontology.subclasses("Table") if not ontology.default_roles(c)]
    height = rounded(rng.uniform(0.70, 0.75), 2)
    return {"id": names.furniture("table"), "cls": str(rng.choice(classes)),
            "pose": {"x": 0.0, "y": rounded(rng.uniform(-0.04, 0.04), 2), "yaw": round(math.pi, 7)},
            "size": [TABLE_DEPTH_M, rounded(rng.uniform(0.8, 1.0), 2), height], "levels": [height], "board": 0.03,
            "colour": [rounded(v, 2) for v in rng.uniform(0.4, 0.8, 3)]}


def _basket(rng, names: Names) -> dict:
    """The home, beside the robot on its left or right, within reach, its front (local +x)
    turned toward the robot's side as in tabletop_clutter.yaml."""
    ontology = base_ontology()
    classes = [c for c in ontology.subclasses("Basket") if ontology.default_roles(c) <= {"home"}]
    side = 1.0 if rng.random() < 0.5 else -1.0
    return {"id": names.furniture("basket"), "cls": str(rng.choice(classes)), "roles": ["home"],
            "pose": {"x": 0.0, "y": rounded(side * rng.uniform(0.45, 0.50), 2), "yaw": round(-side * math.pi / 2, 7)},
            "size": [0.3, 0.44, 0.55], "levels": [0.50], "board": 0.015,
            "colour": [rounded(v, 2) for v in rng.uniform(0.2, 0.6, 3)]}


def _slots(rng, width: float) -> list[float]:
    gap = float(rng.uniform(*SLOT_GAP_M))
    reach = width / 2 - 0.06
    count = int(np.floor(2 * reach / gap)) + 1
    return [rounded((k - (count - 1) / 2) * gap) for k in range(count)]


def _entry(names, kind, table, row, slot_y) -> dict:
    placement = {"on": table["id"], "level": 0, "offset": [ROWS[row], slot_y], "yaw": 0.0}
    return kind.entry(names.item(kind.cls), placement)


def _set_up(rng, names, catalogue, grid, table, slots, chosen) -> list[Order]:
    """Each chosen situation's target in its own back-row slot near the middle."""
    near = [i for i, y in enumerate(slots) if abs(y) <= TARGET_Y_M]
    picks = [near[int(i)] for i in rng.permutation(len(near))]
    made = []
    for situation, slot in zip(chosen, picks):
        kind = catalogue.fresh(height=TARGET_HEIGHT_M, too_wide=situation == "too_wide")
        if kind is None:
            continue
        grid[("back", slot)] = entry = _entry(names, kind, table, "back", slots[slot])
        if situation == "occluded":
            rows = ["middle"] + (["front"] if rng.random() < 0.5 else [])
            for row in rows:
                occluder = catalogue.fresh(height=(kind.size[2] + OCCLUDER_TALLER_M, MAX_HEIGHT_M))
                if occluder is not None:
                    catalogue.fillers.add(occluder.cls)
                    grid[(row, slot)] = _entry(names, occluder, table, row, slots[slot])
        made.append(Order(entry["id"], situation, situation not in CAUSES, CAUSES.get(situation)))
    return made


def _reserved(made: list[Order], grid: dict, slots: list[float]) -> set[tuple[str, int]]:
    """The middle and front slots before a plain or too-wide target stay free."""
    reserved = set()
    for (row, slot), entry in grid.items():
        order = next((o for o in made if o.item == entry["id"]), None)
        if row == "back" and order is not None and order.situation != "occluded":
            reserved |= {("middle", slot), ("front", slot)}
    return reserved


def _fill(rng, names, catalogue, grid, table, slots, count, *, reserved) -> None:
    free = [(row, slot) for row in ROWS for slot in range(len(slots))
            if (row, slot) not in grid and (row, slot) not in reserved]
    for index in rng.permutation(len(free))[:max(0, count)]:
        row, slot = free[int(index)]
        kind = catalogue.filler(MAX_HEIGHT_M)
        if kind is not None:
            grid[(row, slot)] = _entry(names, kind, table, row, slots[slot])


def _scene_data(seed: int, table: dict, basket: dict, grid: dict, classes: dict) -> dict:
    data = {
        "name": f"generated_tabletop_{seed}",
        "description": f"Generated by sim.generate.generate_tabletop({seed}): fixed Panda at {table['id']}, "
                       f"{basket['id']} (home) beside it.",
        "robot": {"model": "fixed_panda", "id": "robot_1", "base": {"x": 0.0, "y": 0.0, "yaw": 0.0}},
        "cameras": {"overview": {"eye": [1.9, 1.3, 1.8], "target": [0.45, 0.0, 0.7], "fov": 60,
                                 "width": 640, "height": 480}},
        "furniture": [table, basket],
        "items": [grid[key] for key in sorted(grid, key=lambda k: (list(ROWS).index(k[0]), k[1]))],
    }
    if classes:
        data["classes"] = {name: {"parent": parent} for name, parent in classes.items()}
    return data
