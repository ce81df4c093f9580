"""A way in that fails from the pregrasp outside the furniture's front (the 0.30 m line to an
item deep on an open table crosses a joint limit, or the arm reaching that low pregrasp hits
the table) is tried again from nearer (``TmiParams.pregrasp_min_m``): reached, not given up
as MOTION_FAILED and later called out of reach (issue 25, generated tabletop 13008's chips
tube)."""

from __future__ import annotations

import math

import numpy as np

from planners.actions import Action

TOP_M = 0.71
#: a low, wide box far back on a shallow table (its front at world x 0.27): only the
#: straight face fits the opening
LOW_BOX = (0.107, 0.072, 0.092)


def table_scene(x: float) -> dict:
    table = {"id": "desk_c", "cls": "Table", "pose": {"x": 0.52, "y": 0.0, "yaw": math.pi}, "size": [0.5, 0.83, TOP_M],
             "levels": [TOP_M], "board": 0.03}
    box = {"id": "snack_box_3", "cls": "TeaBox", "shape": "box", "size": list(LOW_BOX), "mass": 0.3,
           "pose": {"x": x, "y": 0.0, "z": TOP_M + LOW_BOX[2] / 2, "yaw": 0.0}}
    return {"name": "shallow_table", "robot": {"model": "fixed_panda", "id": "robot_1", "base": {"x": 0.0, "y": 0.0, "yaw": 0.0}},
            "furniture": [table], "items": [box]}


def test_a_line_that_cannot_be_followed_from_outside_is_tried_from_nearer(rig_factory):
    rig = rig_factory(table_scene(0.68))
    rig.tell_true_pose("snack_box_3")
    outcome = rig.tmi.execute(Action("PickObject", ("robot_1", "snack_box_3", "desk_c")))
    assert outcome.success, outcome.message
    # the first way in, from outside the table's front 0.30 m before the grasp, fails (the
    # arm reaching it low hits the table, or its straight line cannot be followed); one try
    # (one approach yaw) later, the hand went in from 0.10 m
    assert outcome.motions[0]["kind"] == "reach_pregrasp" and outcome.motions[0]["status"] != "SOLVED"
    assert outcome.tries == 1
    truth = np.asarray(rig.world.ground_truth_pose("snack_box_3").position)
    assert truth[2] > TOP_M + LOW_BOX[2] / 2 + 0.01          # lifted off the table
