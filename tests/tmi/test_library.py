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
    assert spec.bind(("coffee_can_1", "display_1")) == {"item": "coffee_can_1", "place": "display_1"}
    with pytest.raises(DomainError, match="expected 2 arguments"):
        spec.bind(("coffee_can_1",))
