"""End to end: two stacking demonstrations with a mug and a box, then a new table with a can
and a different box: the robot puts the can on the box (OMPL in PyBullet), and the check is
by looking again (the learned rules re-recognised in a new cloud)."""

from evaluation.demos import cached_demonstration, stack_scene
from knowplan import Engine
from planners.actions import Action, Cause
from learn import Rule, learn_task, learned_tasks, remember
from perception import Recognisers
from sim.scene.model import scene_from_dict

#: the paper's stacking recognisers (section 4.2: hole, peg and inside off): a mug's handle is
#: a hole, and with it on, two mug demonstrations keep "the hole above the surface" too
STACKING = Recognisers.named(["surface", "base", "mass_center", "touching", "above", "below"])


def test_watch_twice_then_stack_a_can_on_another_box():
    task = learn_task("stack", [cached_demonstration("stack", seed, "mug") for seed in range(2)], recognisers=STACKING)
    assert task.rules == sorted([Rule("object_1", "base", "touching", "object_0", "surface"),
                                 Rule("object_1", "mass_center", "above", "object_0", "surface")])
    with Engine(scene_from_dict(stack_scene(1, split="test")), seed=1) as engine:
        # PlaceOn with an empty hand fails at once with a cause, before any motion
        refused = engine.tmi.execute(Action("PlaceOn", ("robot_1", "can_1", "box_1", "table_1")))
        assert not refused.success and refused.cause is Cause.GRASP_LOST and refused.checks == 0
        remember(engine.kb, task)
        assert learned_tasks(engine.kb) == ["stack"]
        report = engine.do("stack")                     # by name: the rules the KB holds
        can, box = engine.world.ground_truth_pose("can_1"), engine.world.ground_truth_pose("box_1")
        box_top = box.position[2] + engine.world.size_of("box_1")[2] / 2
    assert report.goal == "(on_item can_1 box_1)" and report.roles == {"object_0": "box_1", "object_1": "can_1"}
    assert report.execution.success and [a.action.split("(")[0] for a in report.execution.actions][-2:] == \
        ["PickObject", "PlaceOn"]
    assert all(report.rules_held.values()) and report.success
    assert abs(can.position[2] - 0.06 - box_top) < 0.01          # the can stands on the box (ground truth)
