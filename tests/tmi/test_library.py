"""The declarative action library: decompositions as data, validated on load."""

import textwrap

import pytest

from core.errors import DomainError
from planners.actions import Action
from tmi.actions.move_base import MoveBase
from tmi.executor import load_handler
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
    with pytest.raises(DomainError, match="known: Dock, FindObj, HangOn, MoveBase"):
        load_library()["Dance"]


def test_bad_primitive_is_rejected_with_its_path(tmp_path):
    bad = tmp_path / "lib.yaml"
    bad.write_text("PickObject:\n  handler: tmi.actions.pick:PickObject\n  params: [item]\n"
                   "  steps:\n    - {name: a, primitive: teleport}\n")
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


def test_every_entry_names_a_loadable_handler():
    lib = load_library()
    assert load_handler(lib["MoveBase"]) is MoveBase
    assert {lib[name].handler for name in ("ReleaseObject", "ReleaseAside")} == {"tmi.actions.release:ReleaseObject"}


def test_a_missing_or_unloadable_handler_is_a_domain_error(tmp_path):
    missing = tmp_path / "missing.yaml"
    missing.write_text("Wave:\n  params: [robot]\n  steps:\n    - {name: look, primitive: perceive}\n")
    with pytest.raises(DomainError, match=r"missing.yaml: Wave.handler: expected 'package.module:Class'"):
        load_library(missing)
    unknown = tmp_path / "unknown.yaml"
    unknown.write_text("Wave:\n  handler: no_such_package.hands:Wave\n  params: [robot]\n"
                       "  steps:\n    - {name: look, primitive: perceive}\n")
    with pytest.raises(DomainError, match=r"Wave: handler 'no_such_package.hands:Wave' cannot be loaded"):
        load_handler(load_library(unknown)["Wave"])
    not_a_handler = tmp_path / "not_a_handler.yaml"
    not_a_handler.write_text("Wave:\n  handler: textwrap:dedent\n  params: [robot]\n"
                             "  steps:\n    - {name: look, primitive: perceive}\n")
    with pytest.raises(DomainError, match="is not a tmi.actions.base.ActionHandler"):
        load_handler(load_library(not_a_handler)["Wave"])


def test_a_user_action_runs_through_its_own_handler_without_editing_knowplan(tmp_path, monkeypatch, rig_factory):
    # a user's package: a handler that looks at a furniture (the library's perceive step)
    (tmp_path / "my_actions.py").write_text(textwrap.dedent('''
        from tmi.actions.base import ActionHandler
        from tmi.actions.looking import look
        from tmi import poses

        class Glance(ActionHandler):
            required = ("place",)

            def _perform(self, spec, args, run):
                furniture = poses.furniture_of(self.ctx.kb.kb, args["place"])
                seen = set()
                for step in spec.steps_with("perceive"):
                    seen |= look(self.ctx, furniture.pose.position, run)
                return run.ok("saw " + ", ".join(sorted(seen)))
    '''))
    monkeypatch.syspath_prepend(str(tmp_path))
    library_file = tmp_path / "actions.yaml"
    library_file.write_text("Glance:\n  handler: my_actions:Glance\n  params: [robot, place]\n"
                            "  steps:\n    - {name: glance, primitive: perceive}\n")
    rig = rig_factory("grocery", library=load_library(library_file))
    outcome = rig.tmi.execute(Action("Glance", ("robot_1", "counter_1")))
    assert outcome.success and outcome.message.startswith("saw")
    with pytest.raises(DomainError, match="known: Glance"):
        rig.tmi.execute(Action("PickObject", ("robot_1", "coffee_can_1", "display_1")))
