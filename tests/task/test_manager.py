"""The Task Manager on the real KB with a scripted executor (paper Figure 17, IV.D.1)."""

from __future__ import annotations

import pytest

from planners.actions import Cause
from planners.manager import ORDER_PRIORITY, GoalStatus, RunningGoal, TaskManager
from planners.task import plan_names

from .conftest import ScriptedExecutor, Spot, make_kb

FIG_17A = ["MoveBase", "FindObj", "MoveBase", "PickObject", "MoveBase", "ReleaseObject"]


def _world(truth, believed=None, **executor_options):
    believed = believed or {item: "display_1" for item in truth}
    kb = make_kb(believed)
    return kb, ScriptedExecutor(kb, dict(truth), **executor_options)


@pytest.mark.parametrize("mode", ["offline", "online"])
def test_figure_17a_plan_without_failure(planner, mode):
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)})
    manager = TaskManager(kb, executor, planner=planner, mode=mode)
    manager.order("CoffeeCan", to="counter_1")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED
    assert plan_names(report.actions) == FIG_17A
    assert [str(a) for a in report.actions][2] == "MoveBase(robot_1, display_1, coffee_can_1)"
    assert report.plans[0].actions[3].annotation == "I am picking up coffee_can_1 from display_1"
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]
    assert len(report.plans) == (1 if mode == "offline" else len(FIG_17A))
    assert report.replans == 0


def test_the_goals_held_are_running_goals_with_their_report_and_plan_left(planner):
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)})
    manager = TaskManager(kb, executor, planner=planner)
    goal = manager.order("CoffeeCan", to="counter_1")
    [queued] = manager.queue
    assert isinstance(queued, RunningGoal) and queued.goal is goal and queued.report.goal is goal
    assert queued.remaining is None and manager.current is None  # not planned yet
    seen = []
    executor.on_action = lambda _, action, outcome: seen.append((manager.current.goal, manager.current.remaining))
    [report] = manager.run()
    assert report is queued.report and report.status is GoalStatus.ACHIEVED
    assert len(seen) == len(FIG_17A) and all(held is goal for held, _ in seen), "the running goal is the one queued"
    assert all(isinstance(left, list) for _, left in seen), "while it runs, the plan it has left is known"
    assert manager.current is None and manager.queue == []


@pytest.mark.parametrize("cause", [Cause.GRASP_LOST, Cause.MOTION_FAILED])
def test_figure_17b_failed_pick_relocates_and_moves_base(planner, cause):
    fail = {("PickObject", "coffee_can_1"): [(cause, ())]}
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)}, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED
    names = plan_names(report.actions)
    assert names[:4] == FIG_17A[:4]
    # after the failed pick: perceive again (FindObj; after a slip the TMI has already
    # looked where the item stood, recovery.yaml), a new base pose close to the target, pick
    again = ["FindObj"] if cause is Cause.MOTION_FAILED else []
    assert names[4:] == again + ["MoveBase", "PickObject", "MoveBase", "ReleaseObject"]
    assert report.replans == 1 and report.failures[0].cause is cause


def test_occluded_target_relocates_occluder_first(planner):
    truth = {"coffee_can_1": Spot("display_1", 1, 0.0, x=-0.1), "cookie_box_2": Spot("display_1", 1, 0.0, x=0.08)}
    fail = {("PickObject", "coffee_can_1"): [(Cause.BLOCKED_BY, ("cookie_box_2",))]}
    kb, executor = _world(truth, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED
    actions = [str(a) for a in report.actions]
    aside = next(i for i, a in enumerate(actions) if a.startswith("ReleaseAside(robot_1, cookie_box_2, display_1"))
    picks = [i for i, a in enumerate(actions) if a.startswith("PickObject(robot_1, coffee_can_1")]
    assert picks[0] < aside < picks[-1]  # the failed pick, relocation, then the pick that works
    assert executor.truth["cookie_box_2"].place == "display_1"
    assert sum(a.startswith("ReleaseAside") for a in actions) == 1
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]


def test_item_missing_at_display_is_fetched_from_storage(planner):
    kb, executor = _world({"coffee_can_1": Spot("storage_1", 1, 0.15)})
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED
    finds = [str(a) for a in report.actions if a.name == "FindObj"]
    assert finds == ["FindObj(robot_1, coffee_can_1, display_1)", "FindObj(robot_1, coffee_can_1, storage_1)"]
    assert report.failures[0].cause is Cause.NOT_FOUND
    # not_found(coffee_can_1, display_1) was told, then ended when the can was seen (recovery.yaml lifecycle)
    assert kb.ask("not_found", "coffee_can_1", "F") == []


def test_give_up_returns_to_counter_empty_handed(planner):
    kb, executor = _world({"coffee_can_1": None}, believed={"coffee_can_1": "display_1"})
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.GAVE_UP
    assert "coffee_can_1 not found at counter_1, display_1, storage_1" in report.reason
    # every furniture is searched: the believed display, the storage, then the counter (nearest)
    assert [str(a) for a in report.actions if a.name == "FindObj"] == [
        "FindObj(robot_1, coffee_can_1, display_1)", "FindObj(robot_1, coffee_can_1, storage_1)",
        "FindObj(robot_1, coffee_can_1, counter_1)"]
    assert kb.ask("robot_at", "robot_1", "counter_1") == [{}]
    assert kb.ask("grasped_by", "I", "H") == []


def test_order_during_replenishment_preempts_then_replenishment_resumes(planner):
    truth = {"coffee_can_2": Spot("storage_1", 1, 0.0), "snack_can_1": Spot("display_1", 1, 0.3)}
    believed = {"coffee_can_2": "storage_1", "snack_can_1": "display_1"}
    state = {"ordered": False}

    def customer(executor, action, outcome):
        if action.name == "FindObj" and not state["ordered"]:
            state["ordered"] = True
            manager.order("SnackCan")  # posted from inside the executor, during a run

    kb, executor = _world(truth, believed=believed, on_action=customer)
    manager = TaskManager(kb, executor, planner=planner)
    [restock] = manager.check_replenishment()
    assert restock.kind == "replenish" and restock.formula == "(on coffee_can_2 display_1)"
    reports = manager.run()
    assert [(r.goal.kind, r.status) for r in reports] == [("order", GoalStatus.ACHIEVED), ("replenish", GoalStatus.ACHIEVED)]
    assert reports[1].preempted == 1
    order_actions = {id(o) for o in reports[0].outcomes}
    assert order_actions  # the order ran between the restock's first and last actions
    assert kb.ask("on_physical", "snack_can_1", "counter_1") == [{}]
    assert kb.ask("on_physical", "coffee_can_2", "display_1") == [{}]


def test_order_during_order_waits_behind_it(planner):
    truth = {"coffee_can_1": Spot("display_1", 1, 0.0), "snack_can_1": Spot("display_1", 1, 0.3)}
    posted = []

    def customer(executor, action, outcome):
        if not posted:
            posted.append(manager.order("SnackCan", priority=ORDER_PRIORITY))

    kb, executor = _world(truth, on_action=customer)
    manager = TaskManager(kb, executor, planner=planner)
    first = manager.order("CoffeeCan")
    reports = manager.run(until_idle=False)
    assert [r.goal for r in reports] == [first, posted[0]]
    assert reports[0].preempted == 0 and all(r.success for r in reports)
    assert plan_names(reports[0].actions) == FIG_17A


def test_replenishment_rule_uses_kb_classes():
    kb, executor = _world({}, believed={"coffee_can_1": "display_1", "coffee_can_2": "storage_1", "cookie_box_3": "storage_1"})
    manager = TaskManager(kb, executor, planner="pyperplan")
    goals = manager.check_replenishment()
    assert [g.formula for g in goals] == ["(on cookie_box_3 display_1)"]
    assert manager.check_replenishment() == []  # not posted twice


def test_a_failed_restock_is_not_posted_again_when_idle():
    truth = {"cookie_box_3": Spot("storage_1", 1, 0.0)}
    fail = {("PickObject", "cookie_box_3"): [(Cause.MOTION_FAILED, ())] * 20}
    kb, executor = _world(truth, believed={"coffee_can_1": "display_1", "cookie_box_3": "storage_1"}, fail=fail)
    manager = TaskManager(kb, executor, planner="pyperplan", max_replans=2)
    reports = manager.run(until_idle=True)
    assert [(r.goal.formula, r.status) for r in reports] == [("(on cookie_box_3 display_1)", GoalStatus.GAVE_UP)]
    # the same pick failing twice under unchanged conditions is not replanned a third time
    assert sum(a.name == "PickObject" for a in reports[0].actions) == 2
    assert "PickObject(robot_1, cookie_box_3, storage_1) failed 2 times with MOTION_FAILED" in reports[0].reason
    # no blocker, no motion, and no reach check said it is out of reach: named for what failed
    assert reports[0].reason.startswith("no arm motion found, nothing movable in the way (MOTION_FAILED): ")
    assert "out of the arm's reach" not in reports[0].reason
    assert manager.check_replenishment() == []


class _SeenAbove(ScriptedExecutor):
    """The camera sees the item 10 cm above where it stands (resting on something the KB
    does not know): finding and setting it down never make the goal hold, although no
    action fails."""

    def _perceive_all(self, place):
        seen = super()._perceive_all(place)
        for item in seen:
            self._lift(item)
        return seen

    def _ReleaseObject(self, action, robot, item, place):
        outcome = super()._ReleaseObject(action, robot, item, place)
        self._lift(item)
        return outcome

    def _lift(self, item):
        pose = self.kb.pose_of(item)
        above = type(pose)((pose.position[0], pose.position[1], pose.position[2] + 0.10), pose.orientation)
        self.kb.perceive(item, "CoffeeCan", above, self.kb.size_of(item), time=self.tick())


def test_a_plan_that_runs_through_without_reaching_the_goal_counts_as_a_replan(planner):
    kb = make_kb({"coffee_can_1": "counter_1"})
    executor = _SeenAbove(kb, {"coffee_can_1": Spot("counter_1", 0, 0.0)})
    manager = TaskManager(kb, executor, planner=planner, max_replans=2)
    manager.post_goal("(on coffee_can_1 counter_1)")
    [report] = manager.run()
    assert report.status is GoalStatus.FAILED
    assert report.reason == "gave up after 2 replans; the plan ran through without achieving the goal"
    assert report.replans == 3 and report.failures == []
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == []
    assert len(report.plans) == 4 and len(executor.log) < 40  # bounded, not max_steps actions
