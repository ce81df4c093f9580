"""Gymnasium environments of the learned skills; registered by id so any Gymnasium-compatible
library can make them: ``gymnasium.make("knowplan/Grid11-v0")``,
``gymnasium.make("knowplan/Shake-v0")`` (PyBullet, imported on first use)."""

from __future__ import annotations

import gymnasium as gym

from skills.envs.grid import GridWorldEnv

GRID_ID = "knowplan/Grid11-v0"
SHAKE_ID = "knowplan/Shake-v0"

if GRID_ID not in gym.registry:
    gym.register(id=GRID_ID, entry_point="skills.envs.grid:GridWorldEnv")
if SHAKE_ID not in gym.registry:
    gym.register(id=SHAKE_ID, entry_point="skills.envs.shake:ShakeEnv")

__all__ = ["GRID_ID", "SHAKE_ID", "GridWorldEnv"]
