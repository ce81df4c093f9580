"""Policy files: a learned skill saved next to its scene, loaded and checked before use.

A policy file is JSON: what it is (``format``, ``version``), which skill and scene it was
learned for, the names of the states and actions (Table I's 19 states; target/speed
actions), the greedy action of every state, the Q-table, and the learner's and the task's
parameters. ``load_policy`` refuses a file that is not one, is corrupt, or was learned for
another scene or skill, with a ``PolicyFileError`` naming the file and the field.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from core.errors import PolicyFileError, shown

FORMAT = "knowplan-skill-policy"
VERSION = 1
MAX_BYTES = 4_000_000


@dataclass(frozen=True)
class SkillPolicy:
    """A learned deterministic policy: ``actions[state]`` for ``skill`` in ``scene``."""

    skill: str
    scene: str
    states: tuple[str, ...]
    action_names: tuple[str, ...]
    actions: tuple[int, ...]
    q: tuple[tuple[float, ...], ...] = ()
    learner: dict = field(default_factory=dict)
    task: dict = field(default_factory=dict)
    episodes: int = 0

    def action(self, state: int) -> int:
        return self.actions[int(state)]


def policy_path(scene_file: str | Path, skill: str) -> Path:
    """Where a skill's policy for a scene file lives: next to it, ``<scene>.<skill>.policy.json``."""
    scene_file = Path(scene_file)
    return scene_file.with_name(f"{scene_file.stem}.{skill}.policy.json")


def save_policy(policy: SkillPolicy, path: str | Path) -> Path:
    path = Path(path)
    data = {"format": FORMAT, "version": VERSION, "skill": policy.skill, "scene": policy.scene,
            "states": list(policy.states), "action_names": list(policy.action_names), "actions": list(policy.actions),
            "q": [list(row) for row in policy.q], "learner": policy.learner, "task": policy.task,
            "episodes": policy.episodes}
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data, indent=1))
    except OSError as failure:
        raise PolicyFileError(f"{path}: cannot write the policy file: {failure.strerror or failure}") from None
    return path


def _field(data: dict, name: str, kind, path: Path):
    if name not in data:
        raise PolicyFileError(f"{path}: field {name!r} is missing (not a {FORMAT} file?)")
    value = data[name]
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise PolicyFileError(f"{path}: field {name!r}: expected {getattr(kind, '__name__', kind)}, got {shown(value)}")
    return value


def load_policy(path: str | Path, *, skill: str | None = None, scene: str | None = None) -> SkillPolicy:
    """Read and check a policy file; ``skill`` / ``scene``: what it must have been learned for."""
    path = Path(path)
    try:
        if path.stat().st_size > MAX_BYTES:
            raise PolicyFileError(f"{path}: {path.stat().st_size} bytes, more than a policy file holds ({MAX_BYTES})")
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise PolicyFileError(f"{path}: no policy file (learn one: knowplan learn-skill ...)") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as failure:
        raise PolicyFileError(f"{path}: corrupt policy file: {failure}") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise PolicyFileError(f"{path}: not a {FORMAT} file (field 'format': "
                              f"{shown(data.get('format') if isinstance(data, dict) else data)})")
    if data.get("version") != VERSION:
        raise PolicyFileError(f"{path}: field 'version': expected {VERSION}, got {shown(data.get('version'))}")
    found_skill, found_scene = _field(data, "skill", str, path), _field(data, "scene", str, path)
    if skill is not None and found_skill != skill:
        raise PolicyFileError(f"{path}: learned for the skill {found_skill!r}, not {skill!r}")
    if scene is not None and found_scene != scene:
        raise PolicyFileError(f"{path}: learned for the scene {found_scene!r}, not {scene!r}")
    states = _field(data, "states", list, path)
    names = _field(data, "action_names", list, path)
    actions = _field(data, "actions", list, path)
    if len(actions) != len(states):
        raise PolicyFileError(f"{path}: field 'actions': expected one action per state ({len(states)}), "
                              f"got {len(actions)}")
    for index, action in enumerate(actions):
        if isinstance(action, bool) or not isinstance(action, int) or not 0 <= action < len(names):
            raise PolicyFileError(f"{path}: actions[{index}]: expected an action index in 0..{len(names) - 1}, "
                                  f"got {shown(action)}")
    q = data.get("q", [])
    if not isinstance(q, list) or any(not isinstance(row, list) or len(row) != len(names)
                                      or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in row)
                                      for row in q):
        raise PolicyFileError(f"{path}: field 'q': expected rows of {len(names)} finite numbers")
    return SkillPolicy(found_skill, found_scene, tuple(map(str, states)), tuple(map(str, names)), tuple(actions),
                       tuple(tuple(float(v) for v in row) for row in q), dict(data.get("learner") or {}),
                       dict(data.get("task") or {}), int(data.get("episodes") or 0))


def policy_from_learner(learner, *, skill: str, scene: str, states, action_names, task: dict[str, Any] | None = None,
                        episodes: int = 0) -> SkillPolicy:
    """The learner's greedy policy (lowest index on ties) and its Q-table as a ``SkillPolicy``."""
    return SkillPolicy(skill, scene, tuple(states), tuple(action_names),
                       tuple(int(a) for a in learner.policy()), tuple(tuple(float(v) for v in row) for row in learner.q),
                       learner.params.as_dict(), dict(task or {}), episodes)
