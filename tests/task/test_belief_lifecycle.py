"""Told facts that end when the world changes (recovery.yaml ``lifecycle``): a failed
relocation, a grasp that pushed a neighbour, a later sighting (real KB, real planners,
scripted executor)."""

from __future__ import annotations

from pathlib import Path

import pytest

from core.errors import DomainError
from core.geometry import Pose
from planners.actions import Action, Cause, Outcome
from planners.manager import GoalStatus, TaskManager
from planners.reactions.lifecycle import parse_lifecycle
from planners.reactions.reactor import Reactor
from planners.reactions.table import load_recovery
from planners.task import load_domain

from .conftest import HAND, SIZES, ScriptedExecutor, Spot, make_kb, world_pose

#: the box stands beside the can (no computed occlusion): only a failed pick tells it
BESIDE = {"coffee_can_1": Spot("display_1", 1, 0.0), "cookie_box_2": Spot("display_1", 1, 0.12)}


def _told_occlusions(kb) -> set[tuple[str, str]]:
    """occludes/2 answers the geometry does not give (the told ones, for these scenes)."""
    return {(a["O"], a["T"]) for a in kb.ask("occludes", "O", "T")}


def test_a_failed_relocation_retracts_its_occlusion(planner):
    """The box falls over when set aside: the can is no longer believed behind it, so the
    next plan picks the can instead of moving the box again."""
    fail = {("PickObject", "coffee_can_1"): [(Cause.BLOCKED_BY, ("cookie_box_2",))],
            ("ReleaseAside", "cookie_box_2"): [(Cause.RELEASE_FAILED, ())]}
    kb = make_kb({item: "display_1" for item in BESIDE})
    seen: list[set] = []

    def falls_over(executor, action, outcome):
        seen.append(_told_occlusions(kb))
        if action.name == "ReleaseAside" and not outcome.success:  # it left the hand and lies elsewhere
            executor.kb.released("cookie_box_2", HAND, executor.tick())
            executor.truth["cookie_box_2"] = spot = Spot("display_1", 1, 0.45)
            kb.perceive("cookie_box_2", "CookieBox", world_pose(spot, (0.2, 0.15, 0.05)), (0.2, 0.15, 0.05),
                        time=executor.tick())

    executor = ScriptedExecutor(kb, dict(BESIDE), fail=fail, on_action=falls_over)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run(until_idle=False)
    actions = [str(a) for a in report.actions]
    assert report.status is GoalStatus.ACHIEVED, (report.reason, actions)
    failed = [i for i, o in enumerate(report.outcomes) if o.cause is Cause.RELEASE_FAILED]
    assert len(failed) == 1
    assert ("cookie_box_2", "coffee_can_1") in seen[failed[0]]  # told before the relocation ...
    assert kb.ask("occludes", "cookie_box_2", "coffee_can_1") == []  # ... and not after it
    later = actions[failed[0] + 1:]
    moving_box = ("FindObj(robot_1, cookie_box_2", "PickObject(robot_1, cookie_box_2", "ReleaseAside(robot_1, cookie_box_2")
    assert not any(a.startswith(moving_box) for a in later), later  # the box is not looked for or moved again
    assert later[-3:] == ["PickObject(robot_1, coffee_can_1, display_1)", "MoveBase(robot_1, coffee_can_1, counter_1)",
                          "ReleaseObject(robot_1, coffee_can_1, counter_1)"]
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]


def _pick(item: str) -> Action:
    return Action("PickObject", ("robot_1", item, "display_1"))


def test_a_grasp_that_pushed_a_neighbour_ends_the_neighbours_occlusions():
    """Blocked picks of two neighbours told occlusions both ways; the grasp of one pushed the
    other: only what the held box is being moved aside for survives it."""
    truth = {"coffee_can_1": Spot("display_1", 1, 0.0), "cookie_box_2": Spot("display_1", 1, 0.12),
             "cookie_box_3": Spot("display_1", 1, 0.24)}
    kb = make_kb({item: "display_1" for item in truth})
    for item, spot in truth.items():
        size = SIZES["CoffeeCan" if item.startswith("coffee") else "CookieBox"]
        kb.perceive(item, None, world_pose(spot, size), size, time=1.0)
    reactor = Reactor(kb, load_recovery(load_domain("fulfillment")))
    for target, blocker in (("coffee_can_1", "cookie_box_2"), ("cookie_box_2", "cookie_box_3"),
                            ("cookie_box_3", "cookie_box_2")):
        reactor.failed(Outcome.failed(_pick(target), Cause.BLOCKED_BY, objects=(blocker,)))
    assert _told_occlusions(kb) == {("cookie_box_2", "coffee_can_1"), ("cookie_box_3", "cookie_box_2"),
                                    ("cookie_box_2", "cookie_box_3")}
    kb.grasped("cookie_box_2", HAND, time=2.0)  # the pick of box 2 pushed box 3 aside by 6 cm
    pushed = world_pose(Spot("display_1", 1, 0.30), SIZES["CookieBox"])
    kb.perceive("cookie_box_3", None, pushed, SIZES["CookieBox"], time=3.0)
    reactor.succeeded(_pick("cookie_box_2"))
    assert _told_occlusions(kb) == {("cookie_box_2", "coffee_can_1")}  # still to be set aside for the can
    kb.released("cookie_box_2", HAND, time=4.0, pose=Pose.from_xyz_yaw(0.0, 2.6, 0.9, 0.0))
    reactor.succeeded(Action("ReleaseAside", ("robot_1", "cookie_box_2", "display_1", "coffee_can_1",
                                              "coffee_can_1")))
    assert _told_occlusions(kb) == set()


def test_a_sighting_ends_not_found_and_a_sighting_elsewhere_ends_unreachable():
    kb = make_kb({"coffee_can_1": "display_1"})
    reactor = Reactor(kb, load_recovery(load_domain("fulfillment")))
    find = Action("FindObj", ("robot_1", "coffee_can_1", "display_1"))
    reactor.failed(Outcome.failed(find, Cause.NOT_FOUND))
    assert kb.ask("not_found", "coffee_can_1", "F") == [{"F": "display_1"}]
    pose = world_pose(Spot("storage_1", 1, 0.0), SIZES["CoffeeCan"])
    kb.perceive("coffee_can_1", None, pose, SIZES["CoffeeCan"], time=1.0)
    reactor.failed(Outcome.failed(_pick("coffee_can_1"), Cause.OUT_OF_REACH))
    assert kb.ask("not_found", "coffee_can_1", "F") == []  # seen since: the search is over
    assert kb.ask("unreachable_from", "coffee_can_1", "F") == [{"F": "display_1"}]
    kb.perceive("coffee_can_1", None, pose, SIZES["CoffeeCan"], time=2.0)  # seen again, same place
    reactor.succeeded(Action("MoveBase", ("robot_1", "counter_1", "storage_1")))
    assert kb.ask("unreachable_from", "coffee_can_1", "F") == [{"F": "display_1"}]
    moved = world_pose(Spot("storage_1", 1, 0.15), SIZES["CoffeeCan"])
    kb.perceive("coffee_can_1", None, moved, SIZES["CoffeeCan"], time=3.0)  # 15 cm away: it moved
    reactor.succeeded(Action("MoveBase", ("robot_1", "storage_1", "counter_1")))
    assert kb.ask("unreachable_from", "coffee_can_1", "F") == []


@pytest.mark.parametrize("data, named", [
    ({"facts": {"occludes": {"args": ["o", "t"], "retracted_by": {"vanished": ["o"]}}}}, "retracted_by.vanished"),
    ({"facts": {"occludes": {"args": ["o", "t"], "retracted_by": {"moved": ["x"]}}}}, "retracted_by.moved"),
    ({"moved_m": -1}, "lifecycle.moved_m"),
    ({"moves_item": {"pick": ["FELL"]}}, "moves_item.pick"),
])
def test_a_bad_lifecycle_is_refused_naming_the_field(data, named):
    with pytest.raises(DomainError, match=named):
        parse_lifecycle(data, Path("recovery.yaml"))
