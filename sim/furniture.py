"""How each furniture kind is built from boxes, as a registry by ontology class.

A scene's furniture class is any subclass of ``Furniture`` in the (scene-extended)
ontology; it is built by the builder of the one ancestor class that has one
(``ServiceCounter`` -> ``Counter``, ``Display`` -> ``Shelf``). ``builder_kind`` finds
it, or raises ``SceneError`` naming the class and the builders there are. The kind
also decides the usable area and the free height above a level (``Furniture.kind``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable, Iterable

from core.errors import SceneError

if TYPE_CHECKING:
    from sim.scene import Furniture

Box = tuple[tuple[float, float, float], tuple[float, float, float]]  # (centre, size) in the furniture frame


def shelf_boxes(furniture: "Furniture") -> list[Box]:
    """A solid plinth up to the lowest level, one board a level above it, a top board,
    two sides and a back (at local -x). Open at +x."""
    depth, width, height = furniture.size
    t, levels = furniture.board, furniture.levels
    boxes = [((0.0, 0.0, levels[0] / 2), (depth, width - 2 * t, levels[0]))]  # plinth
    for level in levels[1:]:
        boxes.append(((t / 2, 0.0, level - t / 2), (depth - t, width - 2 * t, t)))
    boxes.append(((0.0, 0.0, height - t / 2), (depth, width, t)))  # top board
    for side in (-1, 1):
        boxes.append(((0.0, side * (width - t) / 2, (height - t) / 2), (depth, t, height - t)))
    boxes.append(((-(depth - t) / 2, 0.0, height / 2), (t, width - 2 * t, height - t)))  # back
    return boxes


def counter_boxes(furniture: "Furniture") -> list[Box]:
    """A solid block up to its top."""
    depth, width, _ = furniture.size
    return [((0.0, 0.0, furniture.levels[0] / 2), (depth, width, furniture.levels[0]))]


def table_boxes(furniture: "Furniture") -> list[Box]:
    """A top board on four legs."""
    depth, width, _ = furniture.size
    t, top, leg = furniture.board, furniture.levels[0], 0.05
    boxes = [((0.0, 0.0, top - t / 2), (depth, width, t))]
    for sx in (-1, 1):
        for sy in (-1, 1):
            boxes.append(((sx * (depth - leg) / 2, sy * (width - leg) / 2, (top - t) / 2), (leg, leg, top - t)))
    return boxes


def basket_boxes(furniture: "Furniture") -> list[Box]:
    """A stand up to the basket floor and four walls up to the height."""
    depth, width, height = furniture.size
    t, floor = furniture.board, furniture.levels[0]
    wall = height - floor
    boxes = [((0.0, 0.0, floor / 2), (depth, width, floor))]
    for side in (-1, 1):
        boxes.append(((side * (depth - t) / 2, 0.0, floor + wall / 2), (t, width, wall)))
        boxes.append(((0.0, side * (width - t) / 2, floor + wall / 2), (depth - 2 * t, t, wall)))
    return boxes


def dock_boxes(furniture: "Furniture") -> list[Box]:
    """A solid panel of its full size (its charging contacts and marker: ``sim.dock``)."""
    depth, width, height = furniture.size
    return [((0.0, 0.0, height / 2), (depth, width, height))]


#: Ontology class -> the function that builds its boxes.
FURNITURE_BUILDERS: dict[str, Callable[["Furniture"], list[Box]]] = {
    "Shelf": shelf_boxes, "Counter": counter_boxes, "Table": table_boxes, "Basket": basket_boxes,
    "Dock": dock_boxes,
}


def builder_kind(cls: str, ancestors: Iterable[str]) -> str:
    """The one class among ``ancestors`` (of ``cls``, itself included) that has a builder."""
    kinds = sorted(set(ancestors) & set(FURNITURE_BUILDERS))
    if len(kinds) == 1:
        return kinds[0]
    if not kinds:
        raise SceneError(f"no builder for furniture class {cls!r}; declare it under one of "
                         f"{', '.join(FURNITURE_BUILDERS)} (the builders there are)")
    raise SceneError(f"furniture class {cls!r} is under several built classes ({', '.join(kinds)}); expected one")


def furniture_boxes(furniture: "Furniture") -> list[Box]:
    """(centre, size) of the boxes a furniture is made of, in its own frame."""
    return FURNITURE_BUILDERS[furniture.kind](furniture)
