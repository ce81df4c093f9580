"""A release that lands a little aside of its slot but stands upright on the place is the
effect the plan wanted (make demo: a milk carton seen 3.5 cm off, RELEASE_FAILED, a replan that
only looked and found it there). Real simulator, perception, motion and KB; the slot tolerance
is made tighter than any real release lands, so the item is always "aside"."""

from __future__ import annotations

from tests.tmi.recovery_world import act
from tests.tmi.test_release_recovery import COUNTER, furnished, holding_rig
from tmi.params import TmiParams


def test_an_upright_item_on_the_place_but_aside_of_the_slot_is_released(rig_factory):
    rig = holding_rig(rig_factory, furnished(COUNTER), params=TmiParams(release_tolerance_m=1e-4))
    assert rig.tmi.execute(act("MoveBase", "soda_can_1", "counter_1")).success
    outcome = rig.tmi.execute(act("ReleaseObject", "soda_can_1", "counter_1"))
    assert outcome.success, outcome.message
    assert "m from the slot" in outcome.message, outcome.message
    assert rig.kb.ask("on_physical", "soda_can_1", "counter_1") == [{}]
    assert rig.kb.hand_state()["holding"] is None
