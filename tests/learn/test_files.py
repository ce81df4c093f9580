"""Learned tasks stored in the KB (listed by query), saved and loaded, corrupt files named;
explanations in words; grounding refusals; the ``knowplan learn`` / ``do`` argument errors."""

import json

import pytest

from core.errors import OptionError, RuleFileError, TaskGroundingError
from evaluation import clouds as C
from kb import KnowledgeBase
from knowplan.cli.main import main
from learn import LearnedTask, Rule, learned_tasks, load, recall, remember
from learn.grounding import ground
from learn.scene import describe
from perception import PerceptionParams, Recognisers, object_entity

STACK = LearnedTask("stack", [Rule("object_1", "base", "touching", "object_0", "surface"),
                              Rule("object_1", "mass_center", "above", "object_0", "surface")], demonstrations=2)
HANG = LearnedTask("hang", [Rule("object_0", "peg", "inside", "object_1", "hole")])


def test_explained_in_words():
    assert STACK.explain() == ["object_1's base must touch object_0's surface",
                               "object_1's mass center must be above object_0's surface"]
    assert "no rule (nothing moved" in LearnedTask("x", [], why="nothing moved").explain()[0]


def test_the_kb_lists_learned_tasks_by_query():
    with KnowledgeBase() as kb:
        remember(kb, STACK)
        remember(kb, HANG)
        remember(kb, STACK)                          # told again: replaced, not doubled
        assert learned_tasks(kb) == ["hang", "stack"]
        assert recall(kb, "stack") == STACK.rules
        assert kb.ask("learned_rule", "stack", "object_1", "F", "touching", "R", "G") == \
            [{"F": "base", "R": "object_0", "G": "surface"}]
        with pytest.raises(Exception, match="no learned task 'pour'; known: hang, stack"):
            recall(kb, "pour")


def test_saved_and_loaded(tmp_path):
    path = STACK.save(tmp_path / "stack.json")
    again = load(path)
    assert again.rules == STACK.rules and again.demonstrations == 2 and again.name == "stack"


def test_the_demonstrations_scene_graphs_are_saved_with_the_task(tmp_path):
    from evaluation.demos import cached_demonstration
    from learn import learn_task

    task = learn_task("stack", [cached_demonstration("stack", 0, "mug")])
    assert len(task.scenes) == 1 and task.scenes[0]["moved"]
    after = task.scenes[0]["after"]
    assert {link["relation"] for link in after["links"]} >= {"has", "touching"}
    again = load(task.save(tmp_path / "stack.json"))
    assert again.scenes == json.loads(json.dumps(task.scenes)) and again.rules == task.rules


@pytest.mark.parametrize("text, field", [
    ("not json {", "expected JSON"),
    (json.dumps({"format": "other"}), "format"),
    (json.dumps({"format": "knowplan-learned-task/1", "name": "Stack!", "rules": []}), "name"),
    (json.dumps({"format": "knowplan-learned-task/1", "name": "stack", "rules": {}}), "rules: expected a list"),
    (json.dumps({"format": "knowplan-learned-task/1", "name": "stack", "rules": [["object_1", "base"]]}),
     r"rules\[0\]"),
    (json.dumps({"format": "knowplan-learned-task/1", "name": "stack",
                 "rules": [["object_7", "base", "touching", "object_0", "surface"]]}), "roles must be"),
    (json.dumps({"format": "knowplan-learned-task/1", "name": "stack", "rules": [], "min_support": 0}),
     "min_support"),
    (json.dumps({"format": "knowplan-learned-task/1", "name": "stack", "rules": [], "scenes": {}}),
     "scenes: expected a list"),
    (json.dumps({"format": "knowplan-learned-task/1", "name": "stack", "rules": [],
                 "scenes": [{"before": {"nodes": []}, "after": {"nodes": [], "links": []}}]}), r"scenes\[0\]"),
])
def test_corrupt_rule_files_are_named(tmp_path, text, field):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(RuleFileError, match=field) as error:
        load(path)
    assert str(path) in str(error.value)
    with pytest.raises(RuleFileError, match="cannot read"):
        load(tmp_path / "missing.json")


def scene_of(*shapes):
    """A scene graph of objects built from purpose-built clouds (no simulator)."""
    objects = [object_entity(C.shape_cloud(boxes, position=position), None, f"o{n}")
               for n, (boxes, position) in enumerate(shapes)]
    from perception.cloud import to_open3d
    import open3d as o3d
    for obj in objects:
        cloud = to_open3d(obj.points)
        cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=0.015, max_nn=24))
        obj.normals = __import__("numpy").asarray(cloud.normals)
    return describe(objects, Recognisers.all(), PerceptionParams())


def test_grounding_chooses_the_can_for_the_top_and_refuses_a_wider_top():
    scene = scene_of((C.solid_box(0.2, 0.15, 0.08), (0.0, 0.0, 0.0)), (C.solid_box(0.06, 0.06, 0.12), (0.0, 0.3, 0.0)))
    grounding = ground(STACK, scene)
    assert grounding.roles == {"object_1": "o1", "object_0": "o0"}
    assert any("does not fit" in why for why in grounding.refused)       # the box on the can was refused
    assert grounding.goal({"o0": "box_1", "o1": "can_1"}) == "(on_item can_1 box_1)"
    # a mug (open top: no surface, so it can only be the top) wider than the box's top
    wide = scene_of((C.solid_box(0.07, 0.06, 0.08), (0.0, 0.0, 0.0)), (C.mug(diameter=0.12), (0.0, 0.3, 0.0)))
    with pytest.raises(TaskGroundingError, match="does not fit on"):
        ground(STACK, wide)


def test_grounding_names_the_missing_feature():
    boxes = scene_of((C.solid_box(0.2, 0.15, 0.08), (0.0, 0.0, 0.0)), (C.solid_box(0.06, 0.06, 0.12), (0.0, 0.3, 0.0)))
    with pytest.raises(TaskGroundingError, match="no object in the scene has hole"):
        ground(LearnedTask("hang", [Rule("object_0", "peg", "inside", "object_1", "hole")]), boxes)
    with pytest.raises(TaskGroundingError, match="has no rules"):
        ground(LearnedTask("empty", [], why="nothing moved"), boxes)


def test_cli_bad_input_is_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("KNOWPLAN_LEARNED_DIR", str(tmp_path))
    assert main(["learn", "Stack!", "--demo", "a.yaml", "b.yaml"]) == 2
    assert "OptionError: task name" in capsys.readouterr().err
    assert main(["learn", "stack", "--demo", "a.yaml", "b.yaml", "--min-support", "0"]) == 2
    assert "--min-support" in capsys.readouterr().err
    assert main(["learn", "stack", "--demo", str(tmp_path / "nope.yaml"), "b.yaml"]) == 2
    assert "SceneError" in capsys.readouterr().err
    assert main(["do", "stack", "tabletop_clutter"]) == 2
    err = capsys.readouterr().err
    assert "RuleFileError: no learned task 'stack'" in err and err.count("\n") == 1
    (tmp_path / "stack.json").write_text("{broken")
    assert main(["do", "stack", "tabletop_clutter"]) == 2
    assert "not a learned-task file" in capsys.readouterr().err


def test_cli_learns_from_scene_files_and_prints_the_rules_after_each_demonstration(tmp_path, capsys):
    from core.paths import REPO_ROOT
    demos = REPO_ROOT / "domains" / "scenes" / "demos"
    out = tmp_path / "stack.json"
    assert main(["learn", "stack", "--demo", str(demos / "stack_demo_1_before.yaml"),
                 str(demos / "stack_demo_1_after.yaml"), "--rules", str(out)]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert printed[0] == "after demonstration 1: 2 rule(s)"
    assert "  object_1 base touching object_0 surface" in printed
    assert "object_1's base must touch object_0's surface" in printed and printed[-1] == f"saved {out}"
    assert load(out).rules == STACK.rules
