"""Wiring learned skills into an Engine: the policy file next to the scene, if there is one.

A scene file ``domains/scenes/X.yaml`` with ``X.shake.policy.json`` beside it (written by
``knowplan learn-skill shake X``) gets the ShakeOut action: the TMI's skill runner is a
``skills.runner.ShakeRunner`` over the Engine's world. A policy file that is corrupt or
learned for another scene raises ``PolicyFileError`` when the Engine is built.
"""

from __future__ import annotations

from pathlib import Path

from core.errors import SceneError
from sim.scene import resolve_scene_path
from skills.policy import load_policy, policy_path


def scene_file(scene_arg, scene) -> Path | None:
    """The scene's file: the argument the Engine got, else the scene's name under domains/scenes."""
    for candidate in ((scene_arg,) if isinstance(scene_arg, (str, Path)) else ()) + (scene.name,):
        try:
            return resolve_scene_path(candidate)
        except SceneError:
            continue
    return None


def skill_runner_for(scene_arg, scene, world):
    """The skill runner for the scene's learned skills, or None when it has none."""
    path = scene_file(scene_arg, scene)
    if path is None or not policy_path(path, "shake").exists():
        return None
    policy = load_policy(policy_path(path, "shake"), skill="shake", scene=scene.name)
    from skills.runner import ShakeRunner  # the physics of the skill: only for a scene that has one
    return ShakeRunner(world, scene, policy)
