"""A drop that ended on the heap in a shallow basket (tabletop 1107: a can rests on the box
inside, its bottom above the rim): ``heaped_over/2`` holds, the basket counts as full for
set-asides and deliveries (``planners.state.free_capacity``), and where set-asides go when
the basket is the delivery target (``planners.state.aside_places``): the table first."""

from __future__ import annotations

from core.geometry import Pose
from planners.actions import Action, Cause, Outcome
from planners.reactions.reactor import Reactor
from planners.reactions.table import load_recovery
from planners.state import aside_places, free_capacity
from planners.task import load_domain

from .conftest import put

FLOOR, RIM = 0.5, 0.55  # a tote 5 cm deep, as generated tabletops make them
BOX = (0.116, 0.056, 0.217)
CAN = (0.099, 0.053, 0.221)


def _tote(kb):
    kb.add_furniture("tote_1", "Basket", pose=Pose.from_xyz_yaw(0.0, 0.0, 0.0, 0.0), size=(0.3, 0.44, RIM),
                     levels=[FLOOR])


def test_an_item_resting_on_what_is_inside_is_heaped_over_the_rim_and_not_inside(kb):
    _tote(kb)
    put(kb, "box_1", 0.0, 0.0, FLOOR, cls="CookieBox", size=BOX)
    assert kb.ask("heaped_over", "X", "tote_1") == []
    put(kb, "can_1", 0.01, 0.0, FLOOR + BOX[2], cls="SodaCan", size=CAN)
    assert kb.ask("heaped_over", "X", "tote_1") == [{"X": "can_1"}]
    assert kb.ask("inside", "X", "tote_1") == [{"X": "box_1"}]
    put(kb, "can_2", 0.6, 0.0, FLOOR + BOX[2], cls="SodaCan", size=CAN)  # beside the tote: not over it
    assert kb.ask("heaped_over", "can_2", "tote_1") == []


def test_a_heaped_basket_has_no_free_capacity_although_its_floor_has_room(kb):
    _tote(kb)
    put(kb, "box_1", 0.0, 0.1, FLOOR, cls="CookieBox", size=BOX)
    assert free_capacity(kb, "tote_1") >= 2  # the floor beside the box is free
    put(kb, "can_1", 0.0, 0.1, FLOOR + BOX[2], cls="SodaCan", size=CAN)
    assert free_capacity(kb, "tote_1") == 0


def test_set_asides_leave_the_delivery_basket_while_the_table_has_room():
    free = {"table_1": 5, "tote_1": 4, "bin_1": 2}
    # the goal delivers one item into the tote: the other basket first, then the table
    assert aside_places("table_1", ["bin_1", "tote_1"], free, {"tote_1": 1}) == ["bin_1"]
    assert aside_places("table_1", ["tote_1"], free, {"tote_1": 1}) == ["table_1"]
    # the table full: the delivery basket, while it has room beyond the delivery
    assert aside_places("table_1", ["tote_1"], {**free, "table_1": 0}, {"tote_1": 1}) == ["tote_1"]
    assert aside_places("table_1", ["tote_1"], {"table_1": 0, "tote_1": 1}, {"tote_1": 1}) == []
    # nothing delivered into the tote: it takes what is in the way; heaped (no room): the table
    assert aside_places("table_1", ["tote_1"], free, {}) == ["tote_1"]
    assert aside_places("table_1", ["tote_1"], {**free, "tote_1": 0}, {}) == ["table_1"]


def test_a_set_aside_dropped_on_the_heap_keeps_the_basket_full_when_its_pose_is_forgotten(kb):
    """The relocation's RELEASE_FAILED forgets the dropped item's pose (look for it again); the
    heap it was seen on is told first, so the tote stays full until the item is seen again."""
    _tote(kb)
    kb.add_furniture("table_1", "Table", pose=Pose.from_xyz_yaw(0.6, 0.0, 0.0, 0.0), size=(0.5, 0.9, 0.71),
                     levels=[0.71])
    reactor = Reactor(kb, load_recovery(load_domain("tabletop")))
    put(kb, "box_1", 0.0, 0.1, FLOOR, cls="CookieBox", size=BOX)
    put(kb, "sponge_1", 0.6, 0.0, 0.71, cls="Sponge", size=(0.115, 0.059, 0.102))
    put(kb, "can_1", 0.0, 0.1, FLOOR + BOX[2], cls="SodaCan", size=CAN, time=2.0)   # where the drop left it
    aside = Action("ReleaseAside", ("robot_1", "can_1", "table_1", "tote_1", "sponge_1", "sponge_1"))
    reactor.failed(Outcome(aside, False, Cause.RELEASE_FAILED, ("can_1",)), "sponge_1")
    assert kb.belief("can_1") is None                       # forgotten: to be looked for again
    assert kb.ask("heaped_over", "can_1", "tote_1") == [{}]
    assert free_capacity(kb, "tote_1") == 0
    put(kb, "can_1", 0.6, 0.3, 0.71, cls="SodaCan", size=CAN, time=3.0)  # seen again, off the heap
    reactor.ledger.sweep()
    assert kb.ask("heaped_over", "can_1", "tote_1") == []
    assert free_capacity(kb, "tote_1") >= 2

