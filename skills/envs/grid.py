"""The seed's 11x11 grid world (CQ(lambda) paper, section 3) as a Gymnasium environment.

States are the cells (i, j), observed as the index ``row * size + col``; actions are
north, west, south, east (0..3, the seed's k = 1..4). Reaching the target gives +1 and
ends the episode; moving into an obstacle or off the grid gives -1 and the robot stays
where it was; every other move gives 0. Fast and exact, for tests and benchmarks: the
optimal return is known (``optimal_return``, from breadth-first distances), so a learning
curve can be read as a fraction of it.
"""

from __future__ import annotations

from collections import deque

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from core.errors import SkillError, shown

NORTH, WEST, SOUTH, EAST = range(4)
MOVES = {NORTH: (1, 0), WEST: (0, -1), SOUTH: (-1, 0), EAST: (0, 1)}   # (d_row, d_col); row 0 is the south edge
ACTION_NAMES = ("N", "W", "S", "E")



def default_layout(size: int):
    """Start at the middle of the west edge, target at the middle of the east edge, a wall
    across the middle between them open at both ends (rows 2 .. size-3): the shortest path
    goes round it (18 steps instead of 10 on the 11x11 grid), so exploration alone finds it
    slowly."""
    middle = size // 2
    return (middle, 0), (middle, size - 1), tuple((r, middle) for r in range(2, size - 2))


class GridWorldEnv(gym.Env):
    """An ``size`` x ``size`` grid; ``start`` and ``target`` are (row, col); ``obstacles`` a
    list of (row, col) (defaults: ``default_layout``); ``max_steps`` truncates an episode
    (a count of steps)."""

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def __init__(self, size: int = 11, *, start=None, target=None, obstacles=None,
                 max_steps: int = 500, render_mode: str | None = None):
        if isinstance(size, bool) or not isinstance(size, int) or size < 2:
            raise SkillError(f"GridWorldEnv.size: expected an integer >= 2, got {shown(size)}")
        if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
            raise SkillError(f"GridWorldEnv.max_steps: expected an integer >= 1, got {shown(max_steps)}")
        self.size = size
        default_start, default_target, default_obstacles = default_layout(size)
        start = default_start if start is None else start
        target = default_target if target is None else target
        obstacles = default_obstacles if obstacles is None else obstacles
        self.start = self._cell("start", start)
        self.target = self._cell("target", target)
        self.obstacles = frozenset(self._cell("obstacles[]", cell) for cell in obstacles)
        for name, cell in (("start", self.start), ("target", self.target)):
            if cell in self.obstacles:
                raise SkillError(f"GridWorldEnv.{name}: {cell} is an obstacle")
        self.max_steps = max_steps
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(size * size)
        self.action_space = spaces.Discrete(4)
        self._distance = self._distances()
        if self._distance[self.start] is None:
            raise SkillError(f"GridWorldEnv: the target {self.target} cannot be reached from the start {self.start}")
        self.cell = self.start
        self.steps = 0

    def _cell(self, name, cell) -> tuple[int, int]:
        ok = (isinstance(cell, (list, tuple)) and len(cell) == 2
              and all(isinstance(v, int) and not isinstance(v, bool) and 0 <= v < self.size for v in cell))
        if not ok:
            raise SkillError(f"GridWorldEnv.{name}: expected (row, col) in 0..{self.size - 1}, got {shown(cell)}")
        return int(cell[0]), int(cell[1])

    # ----------------------------------------------------------- gymnasium
    def reset(self, *, seed: int | None = None, options=None):
        super().reset(seed=seed)
        self.cell = self.start
        self.steps = 0
        return self.index(self.cell), {"success": False}

    def step(self, action):
        if not self.action_space.contains(action):
            raise SkillError(f"GridWorldEnv.step: expected an action in 0..3, got {shown(action)}")
        self.steps += 1
        d_row, d_col = MOVES[int(action)]
        row, col = self.cell[0] + d_row, self.cell[1] + d_col
        reward, terminated = 0.0, False
        if not (0 <= row < self.size and 0 <= col < self.size) or (row, col) in self.obstacles:
            reward = -1.0
        else:
            self.cell = (row, col)
            if self.cell == self.target:
                reward, terminated = 1.0, True
        truncated = not terminated and self.steps >= self.max_steps
        return self.index(self.cell), reward, terminated, truncated, {"success": terminated}

    def render(self):
        rows = []
        for row in reversed(range(self.size)):
            rows.append("".join("T" if (row, c) == self.target else "R" if (row, c) == self.cell
                                else "#" if (row, c) in self.obstacles else "." for c in range(self.size)))
        return "\n".join(rows)

    # -------------------------------------------------------------- exact
    def index(self, cell) -> int:
        return cell[0] * self.size + cell[1]

    def _distances(self) -> dict:
        """Breadth-first distance of every free cell to the target (None: unreachable)."""
        distance = {(r, c): None for r in range(self.size) for c in range(self.size)}
        distance[self.target] = 0
        frontier = deque([self.target])
        while frontier:
            row, col = frontier.popleft()
            for d_row, d_col in MOVES.values():
                cell = (row + d_row, col + d_col)
                if cell in distance and distance[cell] is None and cell not in self.obstacles and cell != self.target:
                    distance[cell] = distance[(row, col)] + 1
                    frontier.append(cell)
        return distance

    def shortest_steps(self) -> int:
        return int(self._distance[self.start])

    def optimal_return(self, gamma: float) -> float:
        """The discounted return of a shortest path: +1 at its last step."""
        return float(gamma ** (self.shortest_steps() - 1))

    def optimal_actions(self) -> list[int]:
        """A shortest-path action for every state (index order); 0 for obstacles and the target."""
        actions = []
        for index in range(self.size * self.size):
            cell = divmod(index, self.size)
            best, best_distance = NORTH, None
            for action, (d_row, d_col) in MOVES.items():
                nxt = (cell[0] + d_row, cell[1] + d_col)
                dist = self._distance.get(nxt)
                if dist is not None and nxt not in self.obstacles and (best_distance is None or dist < best_distance):
                    best, best_distance = action, dist
            actions.append(best)
        return actions
