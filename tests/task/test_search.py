"""Looking for an item that is not seen: storage, then behind the items that may hide it (IV.D.1)."""

from __future__ import annotations

from dataclasses import dataclass, field

from planners.actions import Action, Cause
from planners.manager import GoalStatus, TaskManager
from planners.task import merge_moves

from .conftest import ScriptedExecutor, Spot, make_kb


@dataclass
class HidingExecutor(ScriptedExecutor):
    """The camera does not see an item while the item hiding it stands where it stood."""

    hides: dict[str, str] = field(default_factory=dict)  # hidden item -> the item in front of it

    def __post_init__(self):
        self._front = {hider: self.truth[hider] for hider in self.hides.values()}

    def _perceive_all(self, place):
        hidden = {item for item, hider in self.hides.items() if self.truth.get(hider) == self._front[hider]}
        seen = super()._perceive_all(place)
        for item in hidden & set(seen):
            self.kb.forget_pose(item, self.tick())
        return [item for item in seen if item not in hidden]


def _world(truth, hides, believed):
    kb = make_kb(believed)
    return kb, HidingExecutor(kb, dict(truth), hides=hides)


def test_hidden_item_is_found_after_moving_what_may_hide_it(planner):
    truth = {"coffee_can_1": Spot("display_1", 1, 0.0, x=-0.1), "cookie_box_2": Spot("display_1", 1, 0.0, x=0.08)}
    kb, executor = _world(truth, {"coffee_can_1": "cookie_box_2"}, {i: "display_1" for i in truth})
    manager = TaskManager(kb, executor, planner=planner)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED
    actions = [str(a) for a in report.actions]
    finds = [a for a in actions if a.startswith("FindObj")]
    # where it is believed, the storage, behind what may hide it there (before the counter)
    assert finds == ["FindObj(robot_1, coffee_can_1, display_1)", "FindObj(robot_1, coffee_can_1, storage_1)",
                     "FindObj(robot_1, coffee_can_1, display_1)"]
    aside = actions.index("ReleaseAside(robot_1, cookie_box_2, display_1, coffee_can_1, coffee_can_1)")
    assert actions[aside - 1] == "PickObject(robot_1, cookie_box_2, display_1)"
    assert actions.index(finds[-1], aside) > aside
    assert kb.ask("moved_for", "X", "coffee_can_1") == [{"X": "cookie_box_2"}]
    assert kb.ask("not_found", "coffee_can_1", "display_1") == []  # stale after the move, then seen
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]
    # no detour: consecutive base moves are folded into one
    assert not any(a.name == b.name == "MoveBase" for a, b in zip(report.actions, report.actions[1:]))


def test_removals_are_bounded_then_the_robot_gives_up(planner):
    truth = {"coffee_can_1": None,
             "cookie_box_1": Spot("display_1", 1, -0.3, x=0.08), "cookie_box_2": Spot("display_1", 1, 0.3, x=0.08),
             "cookie_box_3": Spot("display_1", 1, 0.0, x=0.08)}
    kb, executor = _world(truth, {}, {i: "display_1" for i in truth})
    manager = TaskManager(kb, executor, planner=planner, max_uncover=2)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.GAVE_UP
    assert report.reason.startswith("coffee_can_1 not found at counter_1, display_1, storage_1 (also looked behind ")
    moved = [a["X"] for a in kb.ask("moved_for", "X", "coffee_can_1")]
    assert len(moved) == 2 and len(set(moved)) == 2
    assert sum(a.name == "ReleaseAside" for a in report.actions) == 2
    assert kb.ask("robot_at", "robot_1", "counter_1") == [{}] and kb.ask("grasped_by", "I", "H") == []


def test_no_removal_without_budget(planner):
    truth = {"coffee_can_1": None, "cookie_box_2": Spot("display_1", 1, 0.0, x=0.08)}
    kb, executor = _world(truth, {}, {i: "display_1" for i in truth})
    manager = TaskManager(kb, executor, planner=planner, max_uncover=0)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run()
    assert report.status is GoalStatus.GAVE_UP and report.reason == "coffee_can_1 not found at counter_1, display_1, storage_1"
    assert not any(a.name == "ReleaseAside" for a in report.actions)


def test_merge_moves_folds_a_detour(planner):
    moves = [Action("MoveBase", ("robot_1", "display_1", "counter_1")), Action("MoveBase", ("robot_1", "counter_1", "storage_1")),
             Action("FindObj", ("robot_1", "coffee_can_1", "storage_1")),
             Action("MoveBase", ("robot_1", "storage_1", "counter_1")), Action("MoveBase", ("robot_1", "counter_1", "storage_1"))]
    merged = merge_moves(moves, planner.domain)
    assert [str(a) for a in merged] == ["MoveBase(robot_1, display_1, storage_1)", "FindObj(robot_1, coffee_can_1, storage_1)"]
    assert merged[0].annotation == "I am moving from display_1 to storage_1"


def test_a_wrong_belief_is_looked_past_when_the_hiders_there_slip(planner):
    """Believed at the storage, truly on the display: every hider at the storage slips from the
    gripper. Each slip counts as one of the removals (recovery.yaml: moved_for_hidden),
    and the looks that find nothing are the search's steps, not replans, so the item's true
    place is looked at within a small replan budget (before: the budget went on the hiders)."""
    truth = {"coffee_can_1": Spot("display_1", 1, 0.0, x=0.08),
             "cookie_box_1": Spot("storage_1", 1, -0.3, x=0.08), "cookie_box_2": Spot("storage_1", 1, 0.3, x=0.08),
             "cookie_box_3": Spot("storage_1", 1, 0.0, x=0.08)}
    believed = {i: "storage_1" for i in truth}
    kb, executor = _world(truth, {}, believed)
    executor.fail = {("PickObject", box): [(Cause.GRASP_LOST, ())] * 3
                     for box in ("cookie_box_1", "cookie_box_2", "cookie_box_3")}

    def slipped(executor, action, outcome):  # the slip knocked it: the KB no longer sees it there
        if action.name == "PickObject" and action.args[1] == "cookie_box_1" and not outcome.success:
            executor.truth["cookie_box_1"] = None
            kb.forget_pose("cookie_box_1", executor.tick())

    executor.on_action = slipped
    manager = TaskManager(kb, executor, planner=planner, max_replans=3, max_uncover=3)
    manager.post_goal("(on coffee_can_1 counter_1)")
    report = manager.run()[0]
    assert report.goal.formula == "(on coffee_can_1 counter_1)"
    assert report.status is GoalStatus.ACHIEVED, report.reason
    assert {a["X"] for a in kb.ask("moved_for", "X", "coffee_can_1")} == {"cookie_box_1", "cookie_box_2",
                                                                          "cookie_box_3"}
    hider_picks = [str(a) for a in report.actions if a.name == "PickObject" and a.args[1].startswith("cookie")]
    assert len(hider_picks) == 3  # each hider tried once
    assert report.replans <= 3 and kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]


def test_looks_that_find_nothing_are_not_replans(planner):
    """An item nowhere, no replan allowed: every place is still looked at once, then the give-up."""
    truth = {"coffee_can_1": None}
    kb, executor = _world(truth, {}, {"coffee_can_1": "display_1"})
    manager = TaskManager(kb, executor, planner=planner, max_replans=0, max_uncover=0)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run()
    assert report.status is GoalStatus.GAVE_UP and report.reason.startswith("coffee_can_1 not found at")
    assert sum(a.name == "FindObj" for a in report.actions) == 3


def test_the_uncounted_looks_are_bounded(planner):
    """The safety net under the search: past 2 x (furniture + max_uncover) looks that found
    nothing, a look counts as a replan again (3 furniture, one removal: 8 looks free)."""
    from planners.actions import Outcome
    from planners.manager import RunningGoal

    kb, executor = _world({"coffee_can_1": None}, {}, {"coffee_can_1": "display_1"})
    manager = TaskManager(kb, executor, planner=planner, max_uncover=1)
    manager.post_goal("(on coffee_can_1 counter_1)")
    entry = manager.queue[0]
    assert isinstance(entry, RunningGoal)
    look = Outcome.failed(Action("FindObj", ("robot_1", "coffee_can_1", "display_1")), Cause.NOT_FOUND, "not seen")
    assert [manager._search_look(entry, look) for _ in range(9)] == [True] * 8 + [False]
    pick = Outcome.failed(Action("PickObject", ("robot_1", "coffee_can_1", "display_1")), Cause.NOT_FOUND, "gone")
    assert not manager._search_look(RunningGoal(entry.goal, entry.report), pick)  # only looks are free
