"""Query processor, world model, safety and threads of the KnowledgeBase."""

import inspect
import json
import threading

import pytest

from kb import Const, KnowledgeBase, QueryError, Var
from core.errors import SceneError
from core.geometry import Pose

from .conftest import CAN, answers, put, shelf


def grocery(kb):
    shelf(kb)
    kb.add_furniture("counter_1", "Counter", pose=Pose.from_xyz_yaw(0, 2, 0, 0), size=(0.6, 1.2, 0.9))
    kb.add_robot("robot_1", hand="hand_1", base_pose=Pose.from_xyz_yaw(2.8, 0, 0, 3.14159))
    kb.add_item("coffee_can_1", "CoffeeCan", size=CAN, mass=0.3, believed_at="display_1")
    kb.add_item("cookie_box_1", "CookieBox", size=(0.05, 0.15, 0.2), believed_at="display_1")
    put(kb, "coffee_can_1", 2.0, 0.0, 0.85)
    put(kb, "cookie_box_1", 2.1, 0.3, 0.85, cls="CookieBox", size=(0.05, 0.15, 0.2))


def test_instance_of_follows_the_subclass_closure(make_kb):
    kb = make_kb()
    grocery(kb)
    assert answers(kb.ask("instance_of", "X", "Item"), "X") == ["coffee_can_1", "cookie_box_1"]
    assert answers(kb.ask("instance_of", "coffee_can_1", "C"), "C") == ["Can", "CoffeeCan", "Item", "SpatialThing"]
    assert kb.ask("instance_of", "display_1", "Furniture") == [{}]
    assert kb.ask("instance_of", "X", Const("Counter")) == kb.ask("instance_of", "X", "'Counter'") == [{"X": "counter_1"}]
    assert len(kb.ask("instance_of", "display_1", Var("Item"))) == 3   # Var forces a variable
    assert kb.individuals("Item") == ["coffee_can_1", "cookie_box_1"]
    assert kb.individuals("Hand") == ["hand_1"]


def test_ask_raw_and_var_objects(make_kb):
    kb = make_kb()
    grocery(kb)
    rows = kb.ask_raw("on_physical(X, display_1), instance_of(X, 'CoffeeCan')")
    assert rows == [{"X": "coffee_can_1"}]
    assert answers(kb.ask("on_physical", Var("x"), "display_1"), "x") == ["coffee_can_1", "cookie_box_1"]
    assert kb.ask_raw("findall(X, on_physical(X, display_1), L), length(L, N)")[0]["N"] == 2


def test_hand_predicates_follow_events(kb):
    grocery(kb)
    assert kb.ask("empty_hand", "H") == [{"H": "hand_1"}]
    assert kb.ask("open_hand", "H") == [{"H": "hand_1"}] and kb.ask("close_hand", "H") == []
    kb.grasped("coffee_can_1", "hand_1", time=2.0)
    kb.set_hand(True, 0.06, time=2.0)
    assert kb.ask("close_hand", "hand_1") == [{}] and kb.ask("open_hand", "hand_1") == []
    assert kb.ask("grasped_by", "O", "hand_1") == [{"O": "coffee_can_1"}]
    assert kb.ask("empty_hand", "hand_1") == []
    assert kb.hand_state()["holding"] == "coffee_can_1"


def test_history_is_kept_and_the_latest_belief_is_used(kb):
    grocery(kb)
    put(kb, "coffee_can_1", 2.0, 0.0, 0.45, time=5.0)      # moved to the lowest level
    put(kb, "coffee_can_1", 2.0, 0.0, 1.25, time=4.0)      # an older, late-arriving detection
    assert kb.ask("on_level", "coffee_can_1", "display_1", "L") == [{"L": 0}]
    history = kb.events("coffee_can_1")
    assert [e["type"] for e in history] == ["VisualObjectPerception"] * 3
    assert [e["time"] for e in history] == [1.0, 5.0, 4.0]
    assert kb.pose_of("coffee_can_1").position[2] == pytest.approx(0.45 + 0.06)


def test_forget_pose_and_believed_at(kb):
    grocery(kb)
    kb.add_item("snack_can_1", "SnackCan", size=CAN, believed_at="display_1")
    assert kb.ask("located", "coffee_can_1") == [{}]
    assert kb.ask("believed_at", "snack_can_1", "F") == [{"F": "display_1"}]   # a-priori stock
    kb.perceive("coffee_can_1", None, Pose.from_xyz_yaw(0.0, 2.0, 0.96), time=3.0)  # seen on the counter
    kb.forget_pose("coffee_can_1", time=4.0)
    assert kb.ask("located", "coffee_can_1") == []
    assert kb.ask("believed_at", "coffee_can_1", "F") == [{"F": "counter_1"}]  # last seen there
    assert kb.pose_of("coffee_can_1") is None
    assert kb.events("coffee_can_1")[-1]["type"] == "BeliefRetraction"


def test_tell_retract_and_declared_predicates(kb):
    grocery(kb)
    kb.tell("not_found", "coffee_can_1", "display_1")
    assert kb.ask("not_found", "X", "Y") == [{"X": "coffee_can_1", "Y": "display_1"}]
    kb.retract("not_found", "coffee_can_1", "display_1")
    assert kb.ask("not_found", "X", "Y") == []
    kb.tell("occludes", "cookie_box_1", "coffee_can_1")          # told computed relation
    assert kb.ask("occludes", "X", "coffee_can_1") == [{"X": "cookie_box_1"}]
    kb.retract("occludes", "X", "Y")
    assert kb.ask("occludes", "X", "coffee_can_1") == []
    kb.declare_told("reserved_for", 2)
    kb.tell("reserved_for", "coffee_can_1", "order_7")
    assert kb.ask("reserved_for", "X", "order_7") == [{"X": "coffee_can_1"}]
    with pytest.raises(QueryError, match="constants"):
        kb.tell("not_found", Var("X"), "display_1")


def test_unknown_predicates_and_bad_arity_name_the_known_ones(kb):
    with pytest.raises(QueryError, match=r"Unknown predicate 'on_top'.*on_physical/2"):
        kb.ask("on_top", "X", "Y")
    with pytest.raises(QueryError, match="takes 2 arguments, got 3"):
        kb.ask("on_physical", "X", "Y", "Z")
    with pytest.raises(QueryError, match=r"halt/0 is not allowed"):
        kb.ask_raw("halt")
    with pytest.raises(QueryError, match=r"shell/1"):
        kb.ask_raw("on_physical(X, Y), shell('rm -rf /')")


def test_prolog_exceptions_become_query_errors(kb):
    shelf(kb)
    with pytest.raises(QueryError, match="instantiated"):
        kb.ask("empty_slot", "display_1", "Size", "P")
    with pytest.raises(QueryError, match="[Ss]yntax"):
        kb.ask_raw("on_physical(X,")
    assert kb.ask("located", "X") == []   # the engine is still alive


def test_injection_string_is_an_ordinary_atom(kb):
    grocery(kb)
    evil = "x'), halt, ('"
    assert kb.ask("on_physical", evil, "S") == []
    assert kb.ask("instance_of", evil, "C") == []
    kb.tell("not_found", evil, "display_1")
    assert kb.ask("not_found", "X", "display_1") == [{"X": evil}]
    kb.add_item(evil, "Mug", size=(0.08, 0.08, 0.1))
    put(kb, evil, 2.0, -0.3, 0.85, cls="Mug", size=(0.08, 0.08, 0.1))
    assert evil in answers(kb.ask("on_physical", "X", "display_1"), "X")
    assert kb.ask("on_physical", "Quote", "display_1")  # still answering


def test_bad_input_names_the_item(kb):
    shelf(kb)
    with pytest.raises(SceneError, match=r"item 'mug_1': size: expected 3 positive numbers"):
        kb.add_item("mug_1", "Mug", size=(0.1, -2, 0.1))
    with pytest.raises(SceneError, match=r"unknown class 'Spaceship'"):
        kb.add_item("ship_1", "Spaceship")
    with pytest.raises(SceneError, match="is not a Item"):
        kb.add_item("shelf_9", "Shelf")
    with pytest.raises(SceneError, match="control characters"):
        kb.add_item("bad\x1eid", "Mug")
    with pytest.raises(QueryError, match="Unknown furniture 'shelf_9'"):
        kb.add_item("mug_2", "Mug", believed_at="shelf_9")


def test_knowledge_bases_are_isolated():
    a, b = KnowledgeBase(loader="rdflib"), KnowledgeBase(loader="rdflib")
    shelf(a)
    put(a, "coffee_can_1", 2.0, 0.0, 0.45)
    assert a.ask("on_physical", "X", "display_1") == [{"X": "coffee_can_1"}]
    assert b.ask("on_physical", "X", "Y") == [] and b.ask("instance_of", "X", "Y") == []
    a.close()
    assert a.ask("instance_of", "X", "Y") == []


def test_eight_threads_of_queries(kb):
    grocery(kb)
    for i in range(20):
        put(kb, f"snack_can_{i}", 1.85 + 0.05 * (i % 4), -0.45 + 0.09 * (i // 4), 0.45, cls="SnackCan")
    expected = answers(kb.ask("on_physical", "X", "display_1"), "X")
    errors = []

    def worker(seed):
        try:
            for n in range(60):
                assert answers(kb.ask("on_physical", "X", "display_1"), "X") == expected
                assert kb.ask("empty_hand", "hand_1") == [{}]
                if n % 10 == 0:
                    kb.tell("not_found", f"ghost_{seed}_{n}", "storage_1")
                    kb.ask_raw("not_found(X, storage_1)")
        except Exception as error:  # collected and re-raised in the main thread
            errors.append(error)

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert errors == []
    assert len(kb.ask("not_found", "X", "storage_1")) == 8 * 6


def test_graph_edges_follow_grasp_and_release(kb):
    grocery(kb)
    graph = kb.graph()
    assert graph.has_edge("coffee_can_1", "display_1", key="on_physical")
    assert graph.has_edge("robot_1", "hand_1", key="has_hand")
    kb.grasped("coffee_can_1", "hand_1", time=2.0)
    graph = kb.graph()
    assert not graph.has_edge("coffee_can_1", "display_1", key="on_physical")
    assert graph.has_edge("coffee_can_1", "hand_1", key="grasped_by")
    kb.released("coffee_can_1", "hand_1", time=3.0, pose=Pose.from_xyz_yaw(0.1, 2.0, 0.96))
    graph = kb.graph()
    assert not graph.has_edge("coffee_can_1", "hand_1", key="grasped_by")
    assert graph.has_edge("coffee_can_1", "counter_1", key="on_physical")
    assert [e["type"] for e in kb.events("coffee_can_1")] == ["VisualObjectPerception", "Grasping", "Releasing"]


def test_graph_html_export(kb, tmp_path):
    grocery(kb)
    path = kb.graph_html(tmp_path / "graph.html")
    text = path.read_text()
    assert "vis-network" in text or "vis.js" in text or "vis" in text
    assert "coffee_can_1" in text and "onPhysical" in text


def test_sparql_over_ontology_and_individuals(make_kb):
    kb = make_kb()
    grocery(kb)
    rows = kb.sparql("SELECT ?x WHERE { ?x a ?c . ?c rdfs:subClassOf* kp:Item } ORDER BY ?x")
    assert [r["x"] for r in rows] == ["coffee_can_1", "cookie_box_1"]
    rows = kb.sparql("SELECT ?a ?b WHERE { ?a kp:onPhysical ?b } ORDER BY ?a")
    assert rows == [{"a": "coffee_can_1", "b": "display_1"}, {"a": "cookie_box_1", "b": "display_1"}]
    rows = kb.sparql("SELECT ?e ?t WHERE { ?e a kp:VisualObjectPerception ; kp:objectActedOn kp:coffee_can_1 ; kp:startTime ?t }")
    assert [r["t"] for r in rows] == [1.0]
    kb.grasped("coffee_can_1", "hand_1", time=2.0)
    assert kb.sparql("ASK { kp:coffee_can_1 kp:graspedBy kp:hand_1 }") == [{"ask": True}]
    with pytest.raises(QueryError, match="SPARQL"):
        kb.sparql("SELECT WHERE {")


def test_snapshot_is_json_able(kb):
    grocery(kb)
    kb.tell("not_found", "tea_box_1", "display_1")
    snapshot = json.loads(json.dumps(kb.snapshot()))
    assert ["coffee_can_1", "display_1"] in snapshot["relations"]["on_physical"]
    assert snapshot["relations"]["not_found"] == [["tea_box_1", "display_1"]]
    assert snapshot["objects"]["coffee_can_1"]["class"] == "CoffeeCan"
    assert snapshot["hands"]["hand_1"]["holding"] is None


def test_lookups(kb):
    grocery(kb)
    assert kb.size_of("coffee_can_1") == CAN
    assert kb.class_of("cookie_box_1") == "CookieBox"
    info = kb.furniture_info("display_1")
    assert info["levels"] == [0.45, 0.85, 1.25] and info["size"] == (0.4, 1.0, 1.4)
    assert kb.pose_of("robot_1").position[0] == pytest.approx(2.8)
    with pytest.raises(QueryError, match="Unknown individual 'nope'"):
        kb.class_of("nope")


def test_a_removed_item_is_forgotten_by_every_rule(kb):
    grocery(kb)
    kb.tell("not_found", "coffee_can_1", "counter_1")
    kb.declare_told("reserved_for", 2)
    kb.tell("reserved_for", "coffee_can_1", "order_7")
    kb.tell("occludes", "cookie_box_1", "coffee_can_1")
    assert kb.ask("on_physical", "coffee_can_1", "display_1") == [{}]
    kb.remove_item("coffee_can_1")
    assert "coffee_can_1" not in kb.individuals(cls="Item")
    assert kb.ask("on_physical", "O", "display_1") == [{"O": "cookie_box_1"}]
    assert kb.ask("located", "O") == [{"O": "cookie_box_1"}] and kb.ask("believed_at", "coffee_can_1", "F") == []
    assert kb.ask("not_found", "X", "Y") == [] and kb.ask("reserved_for", "X", "Y") == []
    assert kb.ask("occludes", "X", "Y") == []
    with pytest.raises(QueryError, match="Unknown item 'coffee_can_1'"):
        kb.remove_item("coffee_can_1")


def test_a_held_item_or_a_furniture_cannot_be_removed(kb):
    grocery(kb)
    kb.grasped("coffee_can_1", "hand_1", time=2.0)
    with pytest.raises(SceneError, match="the robot holds it"):
        kb.remove_item("coffee_can_1")
    with pytest.raises(SceneError, match="is not an item"):
        kb.remove_item("counter_1")
    assert kb.ask("grasped_by", "coffee_can_1", "H") == [{"H": "hand_1"}]


def test_the_methods_of_the_parts_are_the_kbs_with_signature_and_docstring(kb):
    assert str(inspect.signature(kb.hand_state)) == "(hand: 'str | None' = None) -> 'dict[str, Any]'"
    assert "allow_service" in str(inspect.signature(kb.sparql))
    assert "inference_limit" in str(inspect.signature(kb.ask_raw))
    for name in ("pose_of", "individuals", "relations", "graph", "snapshot", "ask_raw"):
        assert getattr(KnowledgeBase, name).__doc__ and getattr(KnowledgeBase, name).__name__ == name
