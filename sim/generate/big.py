"""Big valid scenes for load benchmarks and scale tests: many small boxes on many shelves.

``many_item_scene(n)`` returns a scene dict (``scene_from_dict`` or dump it to YAML) with
exactly ``n`` items standing in rows on the levels of as many shelves as needed, none
overlapping. The item class is declared in the scene (``classes:``), so nothing here
leans on the shipped ontology's item classes or any world's names.
"""

from __future__ import annotations

import numpy as np

#: shelf (depth, width, height), levels and board (metres)
SHELF_SIZE_M = (0.4, 2.0, 1.55)
SHELF_LEVELS_M = (0.3, 0.6, 0.9, 1.2)
BOARD_M = 0.02
#: item box (metres) and the pitch of its slots on a level
ITEM_SIZE_M = (0.05, 0.05, 0.1)
ROWS_DX_M = (-0.1, 0.0, 0.1)
COLUMN_PITCH_M = 0.08
SHELVES_PER_ROW = 10
SHELF_PITCH_M = (1.0, 2.5)


def _slots() -> list[tuple[int, float, float]]:
    """(level, dx, dy) of every slot on one shelf."""
    half_width = SHELF_SIZE_M[1] / 2 - BOARD_M - ITEM_SIZE_M[1] / 2
    columns = int(2 * half_width // COLUMN_PITCH_M) + 1
    dys = [round(-half_width + k * COLUMN_PITCH_M, 4) for k in range(columns)]
    return [(level, dx, dy) for level in range(len(SHELF_LEVELS_M)) for dx in ROWS_DX_M for dy in dys]


def many_item_scene(n_items: int, seed: int = 0) -> dict:
    """A valid scene dict with ``n_items`` items on ``ceil(n_items / slots per shelf)`` shelves."""
    rng = np.random.default_rng(seed)
    slots = _slots()
    shelves = max(1, -(-n_items // len(slots)))
    furniture = [{"id": "bench_home", "cls": "Counter", "roles": ["home"], "pose": {"x": -2.0, "y": 0.0, "yaw": 0.0},
                  "size": [0.6, 1.0, 0.75], "levels": [0.75]}]
    for k in range(shelves):
        x, y = (k % SHELVES_PER_ROW) * SHELF_PITCH_M[0], (k // SHELVES_PER_ROW) * SHELF_PITCH_M[1]
        furniture.append({"id": f"bench_shelf_{k}", "cls": "Shelf", "pose": {"x": x, "y": y, "yaw": 0.0},
                          "size": list(SHELF_SIZE_M), "levels": list(SHELF_LEVELS_M), "board": BOARD_M})
    masses = rng.uniform(0.05, 1.0, n_items)
    items = []
    for index in range(n_items):
        level, dx, dy = slots[index % len(slots)]
        items.append({"id": f"bench_box_{index}", "cls": "BenchBox", "shape": "box", "size": list(ITEM_SIZE_M),
                      "mass": round(float(masses[index]), 3),
                      "placement": {"on": f"bench_shelf_{index // len(slots)}", "level": level, "offset": [dx, dy]}})
    return {"name": f"many_items_{n_items}", "description": f"{n_items} boxes on {shelves} shelves (seed {seed})",
            "classes": {"BenchBox": {"parent": "Item"}},
            "robot": {"model": "mobile_panda", "base": {"x": -1.0, "y": 0.0, "yaw": 0.0}},
            "furniture": furniture, "items": items}
