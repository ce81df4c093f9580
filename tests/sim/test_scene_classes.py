"""Classes and roles of a scene come from the ontology and the scene, never from code."""

import pytest

from core.errors import SceneError
from knowplan.assembly import knowledge_from_scene
from sim import SimWorld, scene_roles
from sim.scene import scene_from_dict

COUNTER = {"cls": "Counter", "pose": {"x": 0.0, "y": 2.0, "yaw": -1.5707963}, "size": [0.6, 1.2, 0.75],
           "levels": [0.75]}
SHELF = {"cls": "Shelf", "pose": {"x": 0.0, "y": 0.0, "yaw": 0.0}, "size": [0.4, 1.0, 1.2], "levels": [0.45, 0.8]}


def _scene(furniture, items=(), **extra):
    data = {"name": "t", "robot": {"model": "mobile_panda", "base": {"x": 1.0, "y": 1.0, "yaw": 0.0}},
            "furniture": list(furniture), "items": list(items), **extra}
    return scene_from_dict(data, source="t.yaml")


def _item(id, cls, **placement):
    return {"id": id, "cls": cls, "shape": "box", "size": [0.06, 0.06, 0.1], "mass": 0.2,
            "placement": {"on": "aisle_a", "level": 1, "offset": [0.05, 0.0], **placement}}


def test_a_single_counter_is_the_home_and_declared_roles_name_the_rest():
    scene = _scene([{"id": "till_1", **COUNTER}, {"id": "aisle_a", **SHELF, "roles": ["display"]},
                    {"id": "back_room", **SHELF, "pose": {"x": 3.0, "y": 0.0, "yaw": 3.14}, "roles": ["storage"]}])
    assert scene_roles(scene) == {"home": ["till_1"], "display": ["aisle_a"], "storage": ["back_room"]}


def test_two_counters_without_roles_are_ambiguous_and_a_declared_home_settles_it():
    furniture = [{"id": "till_1", **COUNTER}, {"id": "till_2", **COUNTER, "pose": {"x": 3.0, "y": 2.0}}]
    with pytest.raises(SceneError, match=r"till_1, till_2 could each be the home.*roles: \[home\]"):
        scene_roles(_scene(furniture))
    furniture[1]["roles"] = ["home"]
    assert scene_roles(_scene(furniture))["home"] == ["till_2"]


def test_a_scene_without_a_home_names_the_furniture_and_the_role_to_declare():
    with pytest.raises(SceneError, match=r"no furniture has the role 'home'; declare `roles: \[home\]` on one of "
                                         r"aisle_a, aisle_b"):
        scene_roles(_scene([{"id": "aisle_a", **SHELF}, {"id": "aisle_b", **SHELF, "pose": {"x": 3.0, "y": 0.0}}]))


def test_two_declared_homes_are_an_error():
    with pytest.raises(SceneError, match="till_1, till_2 are all declared 'home'"):
        _scene([{"id": "till_1", **COUNTER, "roles": ["home"]},
                {"id": "till_2", **COUNTER, "pose": {"x": 3.0, "y": 2.0}, "roles": ["home"]}])


def test_an_unknown_role_is_an_error_naming_the_field():
    with pytest.raises(SceneError, match=r"furniture\[0\]\.roles\[0\]: .*'home', 'display' or 'storage'"):
        _scene([{"id": "till_1", **COUNTER, "roles": ["checkout"]}])


def test_role_classes_of_the_ontology_imply_the_role_and_are_built_as_their_parent():
    scene = _scene([{"id": "till_1", **COUNTER, "cls": "ServiceCounter"}, {"id": "aisle_a", **SHELF, "cls": "Display"},
                    {"id": "back", **SHELF, "cls": "Storage", "pose": {"x": 3.0, "y": 0.0, "yaw": 3.14}}])
    assert [f.kind for f in scene.furniture] == ["Counter", "Shelf", "Shelf"]
    assert scene_roles(scene) == {"home": ["till_1"], "display": ["aisle_a"], "storage": ["back"]}


def test_ontology_item_classes_beyond_the_old_list_are_accepted():
    scene = _scene([{"id": "till_1", **COUNTER}, {"id": "aisle_a", **SHELF}],
                   [_item("toothpaste_1", "ToothpasteBox"), _item("sponge_1", "Sponge", offset=[0.05, 0.2])])
    assert [i.cls for i in scene.items] == ["ToothpasteBox", "Sponge"]


def test_a_declared_yogurt_class_reaches_the_knowledge_base():
    scene = _scene([{"id": "till_1", **COUNTER}, {"id": "aisle_a", **SHELF}], [_item("yogurt_1", "Yogurt")],
                   classes={"Yogurt": {"parent": "Food"}})
    world = SimWorld(scene)
    kb = knowledge_from_scene(scene, world.robot, required_roles=("home",))
    try:
        assert kb.individuals(cls="Food") == ["yogurt_1"]
        assert kb.ask("instance_of", "yogurt_1", "'Item'") == [{}]
        assert kb.with_role("home") == ["till_1"]
    finally:
        kb.close()
        world.close()


def test_an_undeclared_class_and_an_unknown_parent_are_errors():
    with pytest.raises(SceneError, match=r"items\[0\]\.cls: expected an item class of the ontology .*'Yogurt'"):
        _scene([{"id": "aisle_a", **SHELF}], [_item("yogurt_1", "Yogurt")])
    with pytest.raises(SceneError, match="class 'Yogurt': unknown parent 'Dairy'"):
        _scene([{"id": "aisle_a", **SHELF}], [_item("yogurt_1", "Yogurt")], classes={"Yogurt": {"parent": "Dairy"}})


def test_furniture_of_a_class_without_a_builder_is_an_error_not_a_basket(tmp_path):
    extra = tmp_path / "fridge.ttl"
    extra.write_text("@prefix kp: <http://knowplan.org/ontology#> .\n"
                     "@prefix owl: <http://www.w3.org/2002/07/owl#> .\n"
                     "@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n"
                     "kp:Fridge a owl:Class ; rdfs:subClassOf kp:Furniture .\n"
                     "kp:ChillCounter a owl:Class ; rdfs:subClassOf kp:Counter .\n")
    with pytest.raises(SceneError, match=r"furniture\[0\]\.cls: no builder for furniture class 'Fridge'"):
        _scene([{"id": "fridge_1", **COUNTER, "cls": "Fridge"}], ontology=[str(extra)])
    scene = _scene([{"id": "chill_1", **COUNTER, "cls": "ChillCounter"}], ontology=[str(extra)])
    assert scene.furniture[0].kind == "Counter"
    with pytest.raises(SceneError, match=r"furniture\[0\]\.cls: expected a furniture class of the ontology"):
        _scene([{"id": "fridge_1", **COUNTER, "cls": "Fridge"}])
