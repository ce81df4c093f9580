"""End to end with detector="svm": an order fulfilled with classes from the shape
classifier and instances from the KB (PyBullet, SWI-Prolog, unified-planning, OMPL)."""

from __future__ import annotations

from knowplan.engine import Engine


def test_an_order_is_fulfilled_with_the_svm_detector():
    with Engine("grocery", seed=0, detector="svm") as engine:
        engine.post_goal("(on coffee_can_1 counter_1)")
        report = engine.run(until_idle=False)
        assert report.success, report.message
        assert engine.kb.holds("on_physical", "coffee_can_1", "counter_1")
        assert engine.world.grasped is None
        position = engine.world.ground_truth_pose("coffee_can_1").position
        counter = engine.kb.furniture_info("counter_1")
        assert abs(position[2] - (counter["levels"][0] + 0.065)) < 0.02     # standing on the counter top
