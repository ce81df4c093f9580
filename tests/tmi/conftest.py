"""Fixtures: a real SimWorld + Perception + KnowledgeBase + TaskMotionExecutor per scene.

The KB receives what ``known_a_priori`` says (furniture poses, item classes, sizes,
where items are stocked) and the robot's base; item poses only through perception.
"""

from __future__ import annotations

import pytest

from kb.knowledge_base import KnowledgeBase
from knowplan.assembly import knowledge_from_scene
from sim import SimWorld, load_scene
from sim.perception import Perception
from sim.scene import scene_from_dict
from knowplan.assembly import tmi_for_world


def kb_from_scene(scene, robot) -> KnowledgeBase:
    return knowledge_from_scene(scene, robot, loader="rdflib")


class Rig:
    """Everything one test needs, built from a scene; ``close()`` frees the PyBullet client."""

    def __init__(self, scene, *, seed: int = 0, faults=None, **executor_options):
        self.scene = scene
        self.world = SimWorld(scene, seed=seed, faults=faults)
        self.robot = self.world.robot
        # the a-priori sizes of the classes let perception complete half-seen cuboids
        known = {item.cls: tuple(item.size) for item in scene.items}
        self.perception = Perception(self.world, seed=seed, known_sizes=known)
        self.kb = kb_from_scene(scene, self.robot)
        shapes = {item.id: item.shape for item in scene.items}
        self.tmi = tmi_for_world(self.world, self.kb, self.perception, seed=seed, shape_of=shapes.get,
                                 **executor_options)

    def tell_true_pose(self, item: str) -> None:
        """Give the KB an item's pose as a perfect perception would (for motion-only tests)."""
        pose = self.world.ground_truth_pose(item)
        self.kb.perceive(item, self.world.class_of(item), pose, self.world.size_of(item), 1.0, self.world.time)

    def close(self) -> None:
        self.kb.close()
        self.world.close()


@pytest.fixture
def rig_factory():
    rigs = []

    def make(scene, **options):
        if isinstance(scene, dict):
            scene = scene_from_dict(scene, source="test")
        elif isinstance(scene, str):
            scene = load_scene(scene)
        rig = Rig(scene, **options)
        rigs.append(rig)
        return rig

    yield make
    for rig in rigs:
        rig.close()
