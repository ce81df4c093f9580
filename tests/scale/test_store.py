"""The shared world-model store: mirror and replay (embedded Oxigraph and an `oxigraph
serve` endpoint), SPARQL on the store, escaping, and bad input (an unreachable URL, a store
of another version or ontology)."""

from __future__ import annotations

import pytest

from core.errors import QueryError, StoreMismatch, StoreUnavailable
from core.geometry import Pose
from evaluation.oxigraph_server import OxigraphServer, free_port
from kb.knowledge_base import KnowledgeBase
from kb.ontology import OntologyExtension
from kb.store import open_store


def small_kb(extension=None) -> KnowledgeBase:
    kb = KnowledgeBase(loader="rdflib", extension=extension)
    kb.add_furniture("shelf_1", "Shelf", pose=Pose.from_xyz_yaw(0, 0, 0, 0), size=(0.4, 0.8, 1.2), levels=(0.3, 0.8))
    kb.add_item("coffee_can_1", "CoffeeCan", size=(0.07, 0.07, 0.12))
    kb.add_robot("robot_1", hand="hand_1", base_pose=Pose.from_xyz_yaw(1, 0, 0, 3.1), time=0.0)
    return kb


def seen(kb: KnowledgeBase, times) -> None:
    for t in times:
        kb.perceive("coffee_can_1", "CoffeeCan", Pose.from_xyz_yaw(0.1, 0.01 * t, 0.86, 0.2), None, 0.9, float(t))


@pytest.fixture
def server(tmp_path):
    with OxigraphServer(tmp_path / "served") as running:
        yield running


@pytest.fixture(params=["embedded", "http"])
def store_url(request, tmp_path):
    if request.param == "embedded":
        yield str(tmp_path / "store")
    else:
        with OxigraphServer(tmp_path / "served") as running:
            yield running.url


def test_events_are_mirrored_and_replayed_once(store_url):
    kb = small_kb()
    store = open_store(store_url)
    assert store.attach(kb, source="robot_1") == 0
    seen(kb, range(1, 6))
    kb.grasped("coffee_can_1", "hand_1", 7.0)
    rows = store.sparql("SELECT ?t WHERE { ?e a kp:Grasping ; kp:objectActedOn kp:coffee_can_1 ; kp:startTime ?t }")
    assert rows == [{"t": 7.0}]
    assert kb.sparql("SELECT ?t WHERE { ?e a kp:Grasping ; kp:startTime ?t }", on_store=True) == rows
    assert store.count_events() == 7  # the base at time 0, five perceptions, the grasp
    store.close()
    kb.close()
    again = small_kb()
    store = open_store(store_url)
    assert store.attach(again, source="robot_1") == 6  # its own base event at 0 is not replayed
    assert store.count_events() == 7
    assert [e["type"] for e in again.events("coffee_can_1")] == ["VisualObjectPerception"] * 5 + ["Grasping"]
    assert again.hand_state("hand_1")["holding"] == "coffee_can_1"
    assert again.belief("coffee_can_1")["pose"] == Pose.from_xyz_yaw(0.1, 0.05, 0.86, 0.2)
    again.released("coffee_can_1", "hand_1", 8.0, pose=Pose.from_xyz_yaw(1.0, 2.0, 0.8))
    again.remove_item("coffee_can_1")  # a customer took it
    store.close()
    again.close()
    third = small_kb()
    store = open_store(store_url)
    store.attach(third, source="robot_1")
    assert "coffee_can_1" not in third.individuals("Item") and store.count_events() == 9
    store.close()
    third.close()


def test_ids_and_text_are_escaped(tmp_path):
    kb = small_kb()
    store = open_store(tmp_path / "store")
    store.attach(kb, source='robot "1" > }')
    kb.perceive("odd id> } ;", "CoffeeCan", Pose.from_xyz_yaw(0, 0, 1), (0.1, 0.1, 0.1), 1.0, 3.0)
    rows = store.sparql("SELECT ?o ?s WHERE { ?e kp:objectActedOn ?o ; <http://knowplan.org/world#source> ?s ; "
                        "a kp:VisualObjectPerception }")
    assert rows == [{"o": "odd id> } ;", "s": 'robot "1" > }'}]
    with pytest.raises(QueryError, match="SERVICE"):
        store.sparql("SELECT * WHERE { SERVICE <http://example.org/> { ?s ?p ?o } }")
    store.close()
    kb.close()


def test_an_unreachable_endpoint_is_named_at_once():
    url = f"http://127.0.0.1:{free_port()}"
    with pytest.raises(StoreUnavailable, match=url):
        open_store(url)


def test_a_store_of_another_ontology_or_version(tmp_path):
    path = tmp_path / "store"
    store = open_store(path)
    store.attach(small_kb(), source="robot_1")
    store.close()
    other = small_kb(OntologyExtension.of(classes={"Teapot": "Item"}))
    store = open_store(path)
    with pytest.raises(StoreMismatch, match="ontology"):
        store.attach(other, source="robot_1")
    store._backend.update("DELETE WHERE { <urn:knowplan:store> <http://knowplan.org/world#formatVersion> ?v } ; "
                          "INSERT DATA { <urn:knowplan:store> <http://knowplan.org/world#formatVersion> 99 }")
    store.close()
    with pytest.raises(StoreMismatch, match="version 99"):
        open_store(path)


def test_a_locked_embedded_store_is_named(tmp_path):
    first = open_store(tmp_path / "store")
    with pytest.raises(StoreUnavailable, match="SPARQL endpoint"):
        open_store(tmp_path / "store")
    first.close()


def test_the_endpoint_dies_and_comes_back(tmp_path):
    server = OxigraphServer(tmp_path / "served").start()
    try:
        kb = small_kb()
        store = open_store(server.url)
        store.attach(kb, source="robot_1")
        seen(kb, [1, 2])
        server.stop()
        seen(kb, [3, 4])  # the KB keeps working; the events wait
        assert kb.belief("coffee_can_1")["time"] == 4.0
        assert store.sync() == 0 and store.gaps[-1]["until"] is None and store.gaps[-1]["waiting"] == 2
        server.start()
        seen(kb, [5])
        assert store.gaps[-1]["until"] == 5.0 and store.gaps[-1]["from_s"] == 3.0
        assert store.count_events() == 6
        store.close()
        kb.close()
    finally:
        server.stop()
