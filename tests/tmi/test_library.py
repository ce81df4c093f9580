"""The declarative action library: decompositions as data, validated on load."""

import pytest

from kb.errors import DomainError
from tmi.library import load_library


def test_default_library_decomposes_the_four_actions():
    lib = load_library()
    assert set(lib.names()) >= {"PickObject", "ReleaseObject", "MoveBase", "FindObj"}
    pick = [s.name for s in lib["PickObject"].steps]
    assert pick[:3] == ["reach_pregrasp", "approach_grasp", "close_gripper"]
    assert pick[-1] == "return_ready"
    release = [s.primitive for s in lib["ReleaseObject"].steps]
    assert "gripper_open" in release
    assert [s.primitive for s in lib["MoveBase"].steps] == ["base_plan", "base_approach"]
    assert [s.primitive for s in lib["FindObj"].steps] == ["point_camera", "perceive"]


def test_unknown_action_lists_the_known_ones():
    with pytest.raises(DomainError, match="known: FindObj, MoveBase"):
        load_library()["Dance"]


def test_bad_primitive_is_rejected_with_its_path(tmp_path):
    bad = tmp_path / "lib.yaml"
    bad.write_text("PickObject:\n  params: [item]\n  steps:\n    - {name: a, primitive: teleport}\n")
    with pytest.raises(DomainError, match=r"lib.yaml: PickObject.steps\[0\].primitive: expected one of"):
        load_library(bad)


def test_bind_checks_the_arity():
    spec = load_library()["PickObject"]
    assert spec.bind(("robot_1", "coffee_can_1", "display_1")) == {
        "robot": "robot_1",
        "item": "coffee_can_1",
        "place": "display_1",
    }
    with pytest.raises(DomainError, match="expected 3"):
        spec.bind(("coffee_can_1",))


def test_alternative_signatures_follow_both_domains():
    spec = load_library()["ReleaseAside"]
    fulfillment = spec.bind(("robot_1", "cookie_box_1", "display_1", "coffee_can_1", "coffee_can_1"))
    tabletop = spec.bind(("robot_1", "cookie_box_1", "table_1", "basket_1", "coffee_can_1", "coffee_can_1"))
    assert fulfillment["place"] == "display_1" and tabletop["place"] == "basket_1"
    assert [s.primitive for s in spec.steps] == [s.primitive for s in load_library()["ReleaseObject"].steps]
