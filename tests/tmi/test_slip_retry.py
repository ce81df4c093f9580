"""Scenario 4 of the end-to-end issue on the whole engine: a failed grasp (an injected
slip while lifting) is perceived again, the base is adjusted and the pick retried."""

from __future__ import annotations

import knowplan


def test_one_slip_then_find_move_pick_again_and_deliver():
    # seed 8 with p = 0.5: the first grasp slips while lifting, the second holds
    report = knowplan.plan_and_execute("(on coffee_can_1 counter_1)", scene="grocery", seed=8,
                                       faults={"grasp_slip_probability": 0.5})
    steps = [(a.name, a.cause) for a in report.actions]
    assert report.success, steps
    lost = steps.index(("PickObject", "GRASP_LOST"))
    assert steps[lost + 1:lost + 4] == [("FindObj", None), ("MoveBase", None), ("PickObject", None)], steps
    assert [s for s in steps if s[1] == "GRASP_LOST"] == [("PickObject", "GRASP_LOST")]   # exactly one slip
    assert steps[-1] == ("ReleaseObject", None)
