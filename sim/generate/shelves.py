"""Shelves of a generated store and the slots on their levels.

A shelf is 0.4 m deep, 0.8-1.2 m wide, with 2-4 levels between 0.40 and 1.30 m, 0.30-0.40 m
apart, its top board about 0.35 m above the highest level. Items stand in two rows as in
``grocery.yaml``: the front row at furniture-frame x = +0.09, the back row at -0.09, in
y slots at least 0.16 m apart. ``ShelfPlan`` records what stands in (or must stay out of)
each (level, row, slot).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sim.generate.common import TOO_WIDE_M, GeneratorError, rounded

ROWS = {"front": 0.09, "back": -0.09}
DEPTH_M = 0.4
BOARD_M = 0.02
WIDTH_M = (0.8, 1.2)
LEVELS_M = (0.40, 1.30)
LEVEL_GAP_M = (0.30, 0.40)
TOP_ABOVE_M = 0.35
SLOT_GAP_M = (0.16, 0.19)
#: the lowest level at most this high, with a board above: its back row is out of the
#: Panda's reach (its forearm meets the board above, as in grocery.yaml)
LOW_LEVEL_M = 0.43
#: the unreachable shelf's board above its lowest level comes at most this far above it
LOW_GAP_M = 0.33
#: free height kept above an item (the lift after closing, and some room for the fingers)
LIFT_ROOM_M = 0.06


@dataclass
class ShelfPlan:
    """One shelf's entry and what each (level, row, slot) holds or keeps free."""

    entry: dict
    slots: list[float]
    items: dict[tuple[int, str, int], dict] = field(default_factory=dict)
    blocked: set[tuple[int, str, int]] = field(default_factory=set)

    @property
    def id(self) -> str:
        return self.entry["id"]

    @property
    def levels(self) -> list[float]:
        return self.entry["levels"]

    @property
    def role(self) -> str:
        return self.entry["roles"][0]

    def free(self, level: int, row: str, slot: int) -> bool:
        key = (level, row, slot)
        return 0 <= slot < len(self.slots) and key not in self.items and key not in self.blocked

    def headroom(self, level: int) -> float:
        """The tallest item the level takes with room to lift it."""
        ceiling = self.levels[level + 1] if level + 1 < len(self.levels) else self.entry["size"][2]
        return rounded(ceiling - BOARD_M - self.levels[level] - LIFT_ROOM_M)

    def put(self, level: int, row: str, slot: int, entry: dict) -> dict:
        self.items[(level, row, slot)] = entry
        return entry

    def placement(self, level: int, row: str, slot: int) -> dict:
        return {"on": self.id, "level": level, "offset": [ROWS[row], self.slots[slot]], "yaw": 0.0}


def shelf_levels(rng: np.random.Generator, *, low_first: bool = False) -> list[float]:
    """2-4 increasing support heights within ``LEVELS_M``, ``LEVEL_GAP_M`` apart.

    ``low_first``: the lowest at most ``LOW_LEVEL_M`` with the next within ``LOW_GAP_M``
    (its back row is then out of the arm's reach).
    """
    for _ in range(200):
        count = int(rng.integers(2, 5))
        gaps = rng.uniform(*LEVEL_GAP_M, count - 1)
        if low_first:
            gaps[0] = rng.uniform(LEVEL_GAP_M[0], LOW_GAP_M)
        span = float(np.sum(gaps))
        high = min(LEVELS_M[1] - span, LOW_LEVEL_M if low_first else LEVELS_M[1])
        if high < LEVELS_M[0]:
            continue
        first = rng.uniform(LEVELS_M[0], high)
        levels = [round(float(v), 2) for v in first + np.concatenate([[0.0], np.cumsum(gaps)])]
        if levels[-1] <= LEVELS_M[1] and all(b - a >= LEVEL_GAP_M[0] - 1e-9 for a, b in zip(levels, levels[1:])):
            return levels
    raise GeneratorError("levels: no level layout found within the ranges")  # pragma: no cover


def make_shelf(rng: np.random.Generator, shelf_id: str, cls: str, role: str, *, low_first: bool = False) -> ShelfPlan:
    """A shelf entry (without its pose) and its slots."""
    width = rounded(rng.uniform(*WIDTH_M), 2)
    levels = shelf_levels(rng, low_first=low_first)
    height = rounded(levels[-1] + TOP_ABOVE_M, 2)
    colour = [rounded(v, 2) for v in rng.uniform(0.5, 0.9, 3)]
    entry = {"id": shelf_id, "cls": cls, "roles": [role], "pose": None, "size": [DEPTH_M, width, height],
             "levels": levels, "board": BOARD_M, "colour": colour}
    return ShelfPlan(entry, slot_positions(rng, width))


def slot_positions(rng: np.random.Generator, width: float) -> list[float]:
    """Symmetric y slots at least ``SLOT_GAP_M[0]`` apart, each holding the widest item
    (too wide ones included) inside the sides."""
    gap = float(rng.uniform(*SLOT_GAP_M))
    reach = width / 2 - BOARD_M - TOO_WIDE_M[1] / 2 - 0.005
    count = int(np.floor(2 * reach / gap)) + 1
    return [rounded((k - (count - 1) / 2) * gap) for k in range(count)]
