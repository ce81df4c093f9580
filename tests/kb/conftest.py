"""Fixtures for the Knowledge Manager tests: hand-made geometry, both ontology loaders."""

from __future__ import annotations

import pytest

from kb import KnowledgeBase, ONTOLOGY_LOADERS
from core.geometry import Pose

CAN = (0.07, 0.07, 0.12)
LEVELS = [0.45, 0.85, 1.25]


@pytest.fixture(params=ONTOLOGY_LOADERS.names())
def make_kb(request):
    """Factory of empty KBs loaded by each registered ontology loader (rdflib's make_graph style)."""
    created = []

    def factory(**options):
        kb = KnowledgeBase(loader=request.param, **options)
        created.append(kb)
        return kb

    yield factory
    for kb in created:
        kb.close()


@pytest.fixture
def kb():
    """One KB (rdflib loader: the fastest to build) for the geometry tests."""
    knowledge = KnowledgeBase(loader="rdflib")
    yield knowledge
    knowledge.close()


def shelf(kb, id="display_1", x=2.0, y=0.0, yaw=0.0, size=(0.4, 1.0, 1.4), levels=LEVELS, cls="Shelf"):
    """A shelf whose front (+x face) is at x + 0.2 when yaw = 0."""
    kb.add_furniture(id, cls, pose=Pose.from_xyz_yaw(x, y, 0.0, yaw), size=size, levels=levels)


def put(kb, id, x, y, level_z, cls="CoffeeCan", size=CAN, yaw=0.0, time=1.0):
    """Perceive an item standing on a surface of height level_z."""
    kb.perceive(id, cls, Pose.from_xyz_yaw(x, y, level_z + size[2] / 2, yaw), size, time=time)


def answers(rows, name):
    return sorted(row[name] for row in rows)
