"""Hanging executed in physics: two hanging demonstrations (a ring, a hanger frame) -> Table 3's
rules -> a new table with a peg rail and a tag with a loop the teacher never hung: the robot
hangs it on a peg (OMPL in PyBullet, the pose from the perceived peg and hole), and the check is
by looking again. Plus the hang pose's geometry and the compound scene items it needs."""

import math

import numpy as np
import pytest

from core.errors import SceneError
from core.geometry import Pose
from core.paths import REPO_ROOT
from evaluation.demos import cached_demonstration, hang_scene
from knowplan import Engine
from learn import Rule, learn_task, remember
from perception import Recognisers
from planners.actions import Action, Cause
from sim import load_scene
from sim.scene.model import scene_from_dict
from tmi.actions.hang_on import HANG_CLEAR_M, Peg, hang_goals

HANGING = Recognisers.named(["hole", "peg", "mass_center", "below", "inside"])
TABLE_3 = sorted([Rule("object_0", "peg", "inside", "object_1", "hole"),
                  Rule("object_1", "hole", "below", "object_0", "peg"),
                  Rule("object_1", "mass_center", "below", "object_0", "peg")])
SCENE = REPO_ROOT / "domains" / "scenes" / "demos" / "hang_new_table.yaml"


def test_watch_twice_then_hang_a_tag_on_a_peg():
    task = learn_task("hang", [cached_demonstration("hang", seed) for seed in range(2)], recognisers=HANGING)
    assert task.rules == TABLE_3
    with Engine(load_scene(SCENE), seed=0) as engine:
        # HangOn with an empty hand fails at once with a cause, before any motion
        refused = engine.tmi.execute(Action("HangOn", ("robot_1", "tag_1", "rail_1", "table_1")))
        assert not refused.success and refused.cause is Cause.GRASP_LOST and refused.checks == 0
        remember(engine.kb, task)
        report = engine.do("hang")
        tag = engine.world.ground_truth_pose("tag_1")
        told = engine.kb.ask("hung_on", "I", "B")
    assert report.goal == "(hung_on tag_1 rail_1)" and report.roles == {"object_0": "rail_1", "object_1": "tag_1"}
    assert [a.action.split("(")[0] for a in report.execution.actions][-2:] == ["PickObject", "HangOn"]
    assert report.execution.success and report.success and all(report.rules_held.values())
    assert told == [{"I": "tag_1", "B": "rail_1"}]
    # physics is the judge: the tag is off the table (its bottom above the rail's foot), its loop's
    # top bar (at the top of the tag) at the pegs' height
    size = dict((i.id, i.size) for i in load_scene(SCENE).items)["tag_1"]
    top = tag.compose(Pose((0.0, 0.0, size[2] / 2), (0.0, 0.0, 0.0, 1.0))).position[2]
    assert tag.position[2] - size[2] / 2 > 0.72 + 0.03
    assert abs(top - (0.72 + 0.36 + 0.016)) < 0.015


def test_the_hang_pose_puts_the_hole_over_the_peg_and_threads_along_it():
    peg = Peg(np.array([0.6, -0.1, 1.08]), 1.09, np.array([-1.0, 0.0, 0.0]), 0.09)
    hole = {"Z": 0.1, "Top": 0.12, "Yaw": math.pi / 2}
    goals = hang_goals(peg, hole, 0.0, Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)))
    hang, thread, before = (np.asarray(goals[k].position) for k in ("item_goal", "thread", "prerelease"))
    assert hang[:2] == pytest.approx(peg.centre[:2]) and hang[2] + 0.12 == pytest.approx(peg.top + HANG_CLEAR_M)
    assert thread[2] + 0.1 == pytest.approx(peg.centre[2])               # the aperture centred on the peg
    assert before[0] < peg.centre[0] - peg.length / 2 and before[1:] == pytest.approx(thread[1:])   # past the tip
    assert np.asarray(goals["retreat"].position)[0] < hang[0]            # back out along the peg


def test_a_compound_item_whose_boxes_do_not_fill_its_size_is_refused():
    scene = hang_scene(0)
    scene["items"][1]["size"] = [0.3, 0.3, 0.3]
    with pytest.raises(SceneError, match="boxes: their bounding cuboid is"):
        scene_from_dict(scene)
    del scene["items"][1]["boxes"]
    with pytest.raises(SceneError, match="boxes: expected for shape 'compound'"):
        scene_from_dict(scene)


def test_a_tag_hung_on_a_rail_is_checked_from_a_look_at_the_rail():
    # seed 107: seen only from the table's looks and the scene's cameras, the hung loop's far
    # arm was a few points and no hole was found on it: the check also looks at the rail
    from learn import LearnedTask
    with Engine(scene_from_dict(hang_scene(107)), seed=107) as engine:
        remember(engine.kb, LearnedTask("hang", TABLE_3))
        report = engine.do("hang")
    assert report.execution.success and report.success, report.message


def test_a_pegs_points_by_the_hung_loop_stay_the_rails_in_the_check():
    # seed 115: the peg's points by the loop's bars have their normals bent by the bars'; had
    # they gone to the tag, its hole's thinnest axis would be the peg's 5 cm and the peg not
    # inside it: those close to the peg's before-points stay the rail's (``claim_close_m``)
    from learn import LearnedTask
    with Engine(scene_from_dict(hang_scene(115)), seed=115) as engine:
        remember(engine.kb, LearnedTask("hang", TABLE_3))
        report = engine.do("hang")
    assert report.execution.success and report.success, report.message
