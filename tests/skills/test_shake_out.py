"""The learned skill in the engine: policy files (saved, loaded, refused), the CLI that
learns one next to the scene, and ``(emptied bag_1)`` planned and executed end to end:
ShakeOut grasps, lifts, shakes the container empty in physics and sees it empty."""

import json
import shutil

import pybullet as p
import pytest

from core.errors import PolicyFileError
from core.paths import REPO_ROOT
from knowplan.cli.main import main
from knowplan.engine import Engine
from knowplan.skills_wiring import skill_runner_for
from planners.state import told_answers
from sim import load_scene
from skills import QLambda
from skills.policy import load_policy, policy_from_learner, policy_path, save_policy

SCENE = REPO_ROOT / "domains" / "scenes" / "tabletop_shake.yaml"


def test_policy_round_trip_and_refusals(tmp_path):
    learner = QLambda(3, 2)
    learner.q[1, 1] = 0.5
    path = save_policy(policy_from_learner(learner, skill="shake", scene="s", states=["a", "b", "c"],
                                           action_names=["x", "y"], task={"cubes": 5}), tmp_path / "p.json")
    policy = load_policy(path, skill="shake", scene="s")
    assert policy.actions == (0, 1, 0) and policy.task == {"cubes": 5} and policy.learner["alpha"] == 0.95
    with pytest.raises(PolicyFileError, match="learned for the scene 's', not 'other'"):
        load_policy(path, scene="other")
    with pytest.raises(PolicyFileError, match="skill 'shake', not 'pour'"):
        load_policy(path, skill="pour")
    data = json.loads(path.read_text())
    for change, message in (({"actions": [0, 7, 0]}, r"actions\[1\]: expected an action index in 0..1, got 7"),
                            ({"format": "zip"}, "not a knowplan-skill-policy file"),
                            ({"version": 9}, "'version': expected 1, got 9"),
                            ({"q": [[0, "x"]]}, "field 'q'")):
        (tmp_path / "bad.json").write_text(json.dumps({**data, **change}))
        with pytest.raises(PolicyFileError, match=message):
            load_policy(tmp_path / "bad.json")
    (tmp_path / "corrupt.json").write_bytes(b'{"format": "knowplan-skill-po\xff')
    with pytest.raises(PolicyFileError, match="corrupt policy file"):
        load_policy(tmp_path / "corrupt.json")
    with pytest.raises(PolicyFileError, match="no policy file"):
        load_policy(tmp_path / "missing.json")


def test_engine_refuses_a_policy_of_another_scene(tmp_path):
    scene_copy = tmp_path / "tabletop_shake.yaml"
    shutil.copy(SCENE, scene_copy)
    save_policy(policy_from_learner(QLambda(19, 38), skill="shake", scene="grocery", states=["s"] * 19,
                                    action_names=["a"] * 38), policy_path(scene_copy, "shake"))
    with pytest.raises(PolicyFileError, match="learned for the scene 'grocery', not 'tabletop_shake'"):
        skill_runner_for(scene_copy, load_scene(scene_copy), world=None)
    assert main(["plan", str(scene_copy), "(emptied bag_1)"]) == 2     # one named line, no traceback


def test_no_learned_skill_fails_shake_out_and_says_so(tmp_path):
    scene_copy = tmp_path / "tabletop_shake.yaml"
    shutil.copy(SCENE, scene_copy)                        # no policy file beside it
    with Engine(scene_copy) as engine:
        engine.post_goal("(emptied bag_1)")
        report = engine.run()
    assert not report.success
    assert report.actions and report.actions[0].action.startswith("ShakeOut")
    assert "no learned shaking skill" in report.actions[0].message


def test_learn_skill_then_shake_out_end_to_end(tmp_path, capsys):
    scene_copy = tmp_path / "tabletop_shake.yaml"
    shutil.copy(SCENE, scene_copy)
    code = main(["learn-skill", "shake", str(scene_copy), "--episodes", "3", "--plot", str(tmp_path / "c.png")])
    out = capsys.readouterr().out
    assert code == 0 and "empties bag_1" in out and (tmp_path / "c.png").stat().st_size > 0
    assert policy_path(scene_copy, "shake").exists()
    with Engine(scene_copy) as engine:
        engine.post_goal("(emptied bag_1)")
        report = engine.run()
        assert report.success
        names = [record.action for record in report.actions]
        assert names == ["ShakeOut(robot_1, bag_1, table_1)"]
        assert "saw it empty" in report.actions[0].message
        assert engine.kb.holds("emptied", "bag_1")
        # physics, checked by the test only: every cube lies on the table, none in the container
        rig = engine.tmi.ctx.skills.rig
        top = engine.scene.furniture_by_id("table_1").levels[-1]
        heights = [p.getBasePositionAndOrientation(c, physicsClientId=engine.world.client)[0][2] for c in rig.cubes]
        assert all(abs(z - (top + rig.params.cube_size_m / 2)) < 0.02 for z in heights)


def test_learn_skill_grid_and_bad_options(capsys):
    assert main(["learn-skill", "grid", "--learners", "3", "--episodes", "30", "--advisor", "none"]) in (0, 1)
    out = capsys.readouterr().out
    assert "episode  30/30" in out and "greedy return" in out
    assert main(["learn-skill", "grid", "--episodes", "0"]) == 2
    assert main(["learn-skill", "grid", "--advisor", "oracle"]) == 2
    assert main(["learn-skill", "shake"]) == 2
    err = capsys.readouterr().err
    assert "--episodes: expected an integer >= 1, got '0'" in err and "--advisor: expected one of" in err


def test_policy_naming_an_unknown_container_is_refused(tmp_path):
    scene_copy = tmp_path / "tabletop_shake.yaml"
    shutil.copy(SCENE, scene_copy)
    save_policy(policy_from_learner(QLambda(19, 38), skill="shake", scene="tabletop_shake", states=["s"] * 19,
                                    action_names=["a"] * 38, task={"container": "cup_9"}),
                policy_path(scene_copy, "shake"))
    with pytest.raises(PolicyFileError, match="task.container 'cup_9' is not an item of the scene; items: bag_1"):
        skill_runner_for(scene_copy, load_scene(scene_copy), world=None)


def test_a_policy_that_does_not_shake_leaves_cubes_inside_and_shake_out_says_so(tmp_path):
    scene_copy = tmp_path / "tabletop_shake.yaml"
    shutil.copy(SCENE, scene_copy)
    good = load_policy(policy_path(SCENE, "shake"))
    still = QLambda(19, 38)                                # every greedy action: stay at the centre, slowly
    save_policy(policy_from_learner(still, skill="shake", scene="tabletop_shake", states=good.states,
                                    action_names=good.action_names, task=good.task), policy_path(scene_copy, "shake"))
    with Engine(scene_copy) as engine:
        engine.post_goal("(emptied bag_1)")
        report = engine.run()
        assert not report.success and told_answers(engine.kb, "emptied", "X") == []
        assert not (engine.kb.hand_state() or {}).get("holding")   # put back: the hand is free
    first = report.actions[0]
    assert first.action.startswith("ShakeOut") and not first.success
    assert "0 of 5 seen out after 8 moves" in first.message and "5 still inside" in first.message
    assert "put it back on table_1" in first.message
    assert {record.action for record in report.actions} == {"ShakeOut(robot_1, bag_1, table_1)"}


def test_the_planner_takes_shake_out_only_to_empty_a_container():
    from planners.task import SymbolicState, TaskPlanner
    state = SymbolicState()
    state.add_object("robot_1", "robot")
    for place in ("table_1", "basket_1"):
        state.add_object(place, "place")
        state.add("has_space", place)
    state.add("robot_at", "robot_1", "table_1")
    state.add("robot_at", "robot_1", "basket_1")
    state.add("hand_empty", "robot_1")
    for item in ("bag_1", "cup_1"):
        state.add_object(item, "item")
        state.add("candidate", item, "table_1")
        state.add("next_in_way", item, item)
    planner = TaskPlanner("tabletop")
    assert [str(a) for a in planner.plan(state, "(emptied bag_1)").actions] == ["ShakeOut(robot_1, bag_1, table_1)"]
    taken = [a.name for a in planner.plan(state, "(on cup_1 basket_1)").actions]
    assert "ShakeOut" not in taken and taken == ["FindObj", "PickObject", "ReleaseObject"]
