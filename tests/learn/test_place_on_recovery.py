"""A failed PlaceOn and its recovery (tabletop recovery.yaml, kind place_on): the teacher moves
the box after the robot saw it, so the can is let go where the box was and falls to the table;
the release check sees it there (RELEASE_FAILED), the reaction forgets where both are, and the
replanned run looks again and puts the can on the box where it now stands."""

from core.geometry import Pose
from evaluation.demos import stack_scene
from knowplan import Engine
from planners.actions import Cause
from sim.compound import set_pose
from sim.scene.model import scene_from_dict


def test_a_place_on_that_misses_the_moved_box_is_retried_after_looking_again():
    with Engine(scene_from_dict(stack_scene(1, split="test")), seed=1) as engine:
        moved = []

        def teacher(action):
            if action.name == "PlaceOn" and not moved:    # the box is moved while the can is carried
                box = engine.world.ground_truth_pose("box_1")
                set_pose(engine.world, "box_1", Pose((box.position[0], box.position[1] + 0.14, box.position[2]),
                                                     box.orientation))
                moved.append(engine.world.ground_truth_pose("box_1"))

        engine.before_action_hooks.append(teacher)
        engine.post_goal("(on_item can_1 box_1)")
        report = engine.run()
        can, box = engine.world.ground_truth_pose("can_1"), engine.world.ground_truth_pose("box_1")
        box_top = box.position[2] + engine.world.size_of("box_1")[2] / 2
    names = [a.action.split("(")[0] for a in report.actions]
    first = next(a for a in report.actions if a.action.startswith("PlaceOn"))
    assert moved and not first.success and first.cause == Cause.RELEASE_FAILED.name, names
    # after the miss: the box looked for again (its pose was forgotten), the can picked again
    after = names[names.index("PlaceOn") + 1:]
    assert "FindObj" in after and after[-2:] == ["PickObject", "PlaceOn"] and report.success, names
    assert abs(can.position[0] - box.position[0]) < 0.04 and abs(can.position[1] - box.position[1]) < 0.04
    assert abs(can.position[2] - 0.06 - box_top) < 0.01          # the can stands on the moved box
