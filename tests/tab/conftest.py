"""Fixtures of the spoken-command tests: real KBs built from scene files (SWI-Prolog, rdflib).

The KB of a scene holds what the scene declares known a priori, built as the Engine builds
it (``knowplan.assembly.knowledge_from_scene``); the PyBullet world is needed only for the
robot's base and hand, and is closed once the KB is built.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from knowplan.assembly import knowledge_from_scene
from sim import SimWorld, load_scene

E2E_SCENES = Path(__file__).resolve().parents[1] / "e2e" / "scenes"


def kb_of_scene(scene_ref):
    scene = load_scene(scene_ref)
    world = SimWorld(scene, seed=0)
    try:
        return knowledge_from_scene(scene, world.robot, loader="rdflib", required_roles=("home",))
    finally:
        world.close()


@pytest.fixture(scope="module")
def grocery_kb():
    kb = kb_of_scene("grocery")
    yield kb
    kb.close()


@pytest.fixture(scope="module")
def renamed_kb():
    kb = kb_of_scene(E2E_SCENES / "renamed_store.yaml")
    yield kb
    kb.close()
