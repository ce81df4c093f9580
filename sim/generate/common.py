"""What both generators share: the result types, names, item classes and their sizes.

Everything random takes the world's ``numpy.random.Generator`` (CONVENTIONS 11), so a
world is reproduced from its seed. Item classes come from the (scene-extended) ontology,
never from a list here; the only numbers fixed here are the size ranges per shape.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
import yaml

from core.errors import GeneratorError
from kb.ontology import Ontology, OntologyExtension
from core.paths import DOMAINS_DIR
from sim.scene import Scene, scene_from_dict
from sim.scene.classes import extended_ontology

WORDS_FILE = DOMAINS_DIR / "generator" / "words.yaml"

#: every situation an order can be set up in; the last two cannot be achieved
SITUATIONS = ("plain", "occluded", "wrong_belief", "no_belief", "too_wide", "unreachable")
#: the cause the engine should name when it gives an unachievable order up
CAUSES = {"too_wide": "NO_GRASP", "unreachable": "OUT_OF_REACH"}
#: ids of the shipped scenes' furniture: a generated world never reuses them, so nothing
#: can lean on a name (CONVENTIONS 16)
SHIPPED_IDS = frozenset({"counter_1", "display_1", "storage_1", "basket_1", "table_1"})

#: size ranges per shape (metres): graspable items; the gripper opens 0.08 m with 2 mm
#: margins each side (tmi.grasps.GripperModel.fits), so 0.075 is the widest that fits
WIDTH_M = (0.05, 0.075)
DEPTH_M = {"box": (0.05, 0.16), "cylinder": None}  # a cylinder's depth is its diameter
HEIGHT_M = (0.08, 0.24)
#: too wide for the gripper from every side (min horizontal extent >= 0.085 m)
TOO_WIDE_M = (0.085, 0.10)


@dataclass(frozen=True)
class Order:
    """One order the generator set up, with its ground truth.

    ``situation``: one of ``SITUATIONS``; ``achievable``: whether a correct robot fulfils
    it; ``cause``: for an unachievable one, the failure cause it should name (``CAUSES``).
    """

    item: str
    situation: str
    achievable: bool
    cause: str | None = None


@dataclass(frozen=True)
class GeneratedWorld:
    """A generated world: the validated scene, its data (dump it with ``to_yaml``) and the
    orders set up in it. ``orders`` is a tuple (the world is frozen), in the order drawn."""

    seed: int
    kind: str
    scene: Scene
    data: dict = field(repr=False)
    orders: tuple[Order, ...]
    home: str

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.data, sort_keys=False)


def build_world(seed: int, kind: str, data: dict, orders: list[Order], home: str) -> GeneratedWorld:
    """Validate the data as any scene file is validated (fields, classes, overlaps, fits)."""
    scene = scene_from_dict(data, source=f"{data['name']}.yaml")
    return GeneratedWorld(int(seed), kind, scene, data, tuple(orders), home)


def make_rng(seed: int) -> np.random.Generator:
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise GeneratorError(f"seed: expected a non-negative integer, got {seed!r}")
    return np.random.default_rng(int(seed))


# ---------------------------------------------------------------- words and ids
@lru_cache(maxsize=1)
def words() -> dict[str, list[str]]:
    """The generator's word lists (a data file, CONVENTIONS 12)."""
    return yaml.safe_load(WORDS_FILE.read_text())


class Names:
    """Unique snake_case ids for one world, never one of ``SHIPPED_IDS``."""

    def __init__(self, rng: np.random.Generator):
        self.rng = rng
        self.used: set[str] = {"robot_1"}

    def furniture(self, role: str) -> str:
        """A name like ``till_3``, ``checkout_a`` or ``front_desk`` from the role's words."""
        lists = words()
        for _ in range(100):
            name = str(self.rng.choice(lists[role]))
            suffix = str(self.rng.choice(lists["suffixes"]))
            candidate = f"{name}_{suffix}" if suffix else name
            if candidate not in self.used and candidate not in SHIPPED_IDS:
                self.used.add(candidate)
                return candidate
        return self._numbered(str(self.rng.choice(lists[role])))

    def item(self, cls: str) -> str:
        """``coffee_can_4`` for a CoffeeCan: the class in snake_case and a free number."""
        return self._numbered(snake_case(cls), start=int(self.rng.integers(1, 9)))

    def _numbered(self, stem: str, start: int = 1) -> str:
        number = start
        while f"{stem}_{number}" in self.used or f"{stem}_{number}" in SHIPPED_IDS:
            number += 1
        self.used.add(f"{stem}_{number}")
        return f"{stem}_{number}"


def snake_case(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


# ---------------------------------------------------------------- item classes
def declared_class(rng: np.random.Generator, ontology: Ontology) -> str:
    """A new CamelCase class name (``HoneyJar``) the ontology does not have yet."""
    lists = words()
    for _ in range(100):
        name = str(rng.choice(lists["class_stems"])) + str(rng.choice(lists["class_tails"]))
        if name not in ontology.parents:
            return name
    raise GeneratorError("classes: every generated class name is already in the ontology")


def item_leaf_classes(classes: dict[str, str] | None = None) -> list[str]:
    """The Item classes without subclasses in the ontology extended by ``classes``
    (name -> parent), sorted: what a generated item may be."""
    ontology = extended_ontology(OntologyExtension.of((), classes or {}))
    return [c for c in ontology.subclasses("Item") if c != "Item" and ontology.subclasses(c) == [c]]


def base_ontology() -> Ontology:
    return extended_ontology(OntologyExtension.of())


@dataclass(frozen=True)
class ItemKind:
    """What every item of one class looks like in one world (perception completes a
    half-seen item with its class's size, so a class has one size per world)."""

    cls: str
    shape: str
    size: tuple[float, float, float]
    mass: float
    colour: tuple[float, float, float]

    def entry(self, item_id: str, placement: dict, believed_at: Any = ...) -> dict:
        """The scene's item entry; ``believed_at`` left out means "where it stands"."""
        entry = {"id": item_id, "cls": self.cls, "shape": self.shape, "size": list(self.size), "mass": self.mass,
                 "colour": list(self.colour), "placement": placement}
        if believed_at is not ...:
            entry["believed_at"] = believed_at
        return entry


class Catalogue:
    """The classes of one world and their one size each, drawn when first used.

    ``fresh`` hands out a class no item uses yet (ordered items' classes are unique in
    their world, so an order by class would name the same item, and a too-wide item's
    size does not leak into its class's a-priori size).
    """

    def __init__(self, rng: np.random.Generator, classes: list[str], *, max_depth_m: float = DEPTH_M["box"][1]):
        self.rng = rng
        self.free = list(classes)
        self.kinds: dict[str, ItemKind] = {}
        self.max_depth_m = max_depth_m
        self.fillers: set[str] = set()  # classes of unordered items: reusable by other fillers

    def fresh(self, *, height: tuple[float, float] = HEIGHT_M, too_wide: bool = False) -> ItemKind | None:
        """A kind of an unused class, its height drawn in ``height``; None when none is left."""
        if not self.free or height[1] < height[0]:
            return None
        cls = self.free.pop(int(self.rng.integers(len(self.free))))
        kind = self._draw(cls, height, too_wide)
        self.kinds[cls] = kind
        return kind

    def filler(self, max_height: float) -> ItemKind | None:
        """A kind for an unordered item: a class already used (not an ordered one) or a new one."""
        reusable = [k for k in self.kinds.values() if k.size[2] <= max_height and k.cls in self.fillers]
        if reusable and self.rng.random() < 0.6:
            return reusable[int(self.rng.integers(len(reusable)))]
        kind = self.fresh(height=(HEIGHT_M[0], min(HEIGHT_M[1], max_height)))
        if kind is not None:
            self.fillers.add(kind.cls)
        return kind

    def _draw(self, cls: str, height: tuple[float, float], too_wide: bool) -> ItemKind:
        rng = self.rng
        shape = str(rng.choice(["box", "cylinder"]))
        width_range = TOO_WIDE_M if too_wide else WIDTH_M
        h = rounded(rng.uniform(*height))
        if shape == "cylinder":
            d = rounded(rng.uniform(*width_range))
            size = (d, d, h)
        else:
            low, high = (TOO_WIDE_M[0], TOO_WIDE_M[1]) if too_wide else (DEPTH_M["box"][0], self.max_depth_m)
            size = (rounded(rng.uniform(low, max(low, high))), rounded(rng.uniform(*width_range)), h)
        mass = rounded(rng.uniform(0.1, 0.6), 2)
        colour = tuple(rounded(v, 2) for v in rng.uniform(0.1, 0.95, 3))
        return ItemKind(cls, shape, size, mass, colour)


def rounded(value: float, digits: int = 3) -> float:
    """``value`` as a float rounded to ``digits`` decimals: generated scenes hold short numbers
    (a numpy float or 0.30000000000000004 would not read back as written)."""
    return float(round(float(value), digits))
