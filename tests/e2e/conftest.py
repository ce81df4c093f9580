"""End-to-end fixtures: the real Engine (PyBullet, SWI-Prolog, unified-planning, OMPL)."""

from __future__ import annotations

import pytest

from knowplan.engine import Engine
from sim.scene import load_scene, scene_from_dict


@pytest.fixture
def engine_factory():
    engines: list[Engine] = []

    def make(scene="grocery", **options) -> Engine:
        engine = Engine(scene, **options)
        engines.append(engine)
        return engine

    yield make
    for engine in engines:
        engine.close()


@pytest.fixture
def edges_of():
    """``edges_of(engine, item)``: the knowledge-graph edges leaving ``item`` as (relation, item, other)."""

    def edges(engine: Engine, item: str) -> set[tuple[str, str, str]]:
        return {(key, u, v) for u, v, key in engine.kb.graph().out_edges(item, keys=True)}

    return edges


@pytest.fixture
def scene_variant():
    """``scene_variant(edit)``: the grocery scene as a dict, changed by ``edit(data)``, validated."""

    def variant(edit, name: str = "grocery"):
        data = load_scene(name).model_dump()
        edit(data)
        return scene_from_dict(data, source=f"{name} variant")

    return variant
