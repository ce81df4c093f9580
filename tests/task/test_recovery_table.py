"""The failure reactions as data (domains/pddl/*/recovery.yaml): the facts each cause tells
the KB and the plan that follows (real KB, real planners, scripted executor), a domain
whose actions the manager has never heard of, and bad files rejected with the field named."""

from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from pathlib import Path

import pytest
import yaml

from core.errors import DomainError
from core.paths import PDDL_DIR
from planners.actions import Cause
from planners.manager import GoalStatus, TaskManager
from planners.reactions.reactor import Reactor
from planners.reactions.table import STEPS, load_recovery
from planners.task import TaskPlanner, load_domain, plan_names

from .conftest import HAND, SIZES, ScriptedExecutor, Spot, class_of_id, make_kb, world_pose

TOLD = ("unreachable_from", "no_release", "base_near", "not_found", "occludes", "moved_for", "base_blocked")
OCCLUDED = {"coffee_can_1": Spot("display_1", 1, 0.0, x=-0.1), "cookie_box_2": Spot("display_1", 1, 0.0, x=0.08)}


@dataclass
class Watching(ScriptedExecutor):
    """A ScriptedExecutor that notes the told facts and located items before each action."""

    seen: list[dict[str, set]] = field(default_factory=list)

    def execute(self, action):
        facts = {name: {(a["A"], a["B"]) for a in self.kb.ask(name, "A", "B")} for name in TOLD}
        facts["located"] = {a["I"] for a in self.kb.ask("located", "I")}
        self.seen.append(facts)
        return super().execute(action)

    def after(self, report, failed: int) -> dict[str, set]:
        """The KB as the manager left it after the failed action (seen before the next one)."""
        return self.seen[failed + 1]


def _world(truth, believed=None, **options):
    kb = make_kb(believed or {item: "display_1" for item in truth})
    return kb, Watching(kb, dict(truth), **options)


def _failed(report, cause):
    [index] = [i for i, o in enumerate(report.outcomes) if o.cause is cause]
    return index


def _strs(actions):
    return [str(a) for a in actions]


def _order_with_one_failed_pick(planner, cause):
    """Order the coffee can; its first pick fails with ``cause``. (executor, report)"""
    fail = {("PickObject", "coffee_can_1"): [(cause, ())]}
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)}, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED, report.reason
    return executor, report


def test_out_of_reach_at_a_pick_tells_unreachable_and_approaches_again(planner):
    fail = {("PickObject", "coffee_can_1"): [(Cause.OUT_OF_REACH, ())]}
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)}, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED, report.reason
    failed = _failed(report, Cause.OUT_OF_REACH)
    assert str(report.actions[failed]) == "PickObject(robot_1, coffee_can_1, display_1)"
    before, after = executor.seen[failed], executor.after(report, failed)
    assert before["base_near"] == {("robot_1", "coffee_can_1")}
    assert after["unreachable_from"] == {("coffee_can_1", "display_1")}
    assert after["base_near"] == set()  # no longer "close": the next plan moves the base closer
    assert "coffee_can_1" in after["located"]  # the pose is still believed: no FindObj again
    assert _strs(report.plans[1].actions) == [
        "MoveBase(robot_1, display_1, coffee_can_1)", "PickObject(robot_1, coffee_can_1, display_1)",
        "MoveBase(robot_1, coffee_can_1, counter_1)", "ReleaseObject(robot_1, coffee_can_1, counter_1)"]
    assert report.replans == 1


@pytest.mark.parametrize("cause", [Cause.OUT_OF_REACH, Cause.RELEASE_FAILED])
def test_a_held_occluder_that_cannot_be_set_down_is_told_no_release(planner, cause):
    fail = {("PickObject", "coffee_can_1"): [(Cause.BLOCKED_BY, ("cookie_box_2",))],
            ("ReleaseAside", "cookie_box_2"): [(cause, ())]}
    kb, executor = _world(OCCLUDED, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run(until_idle=False)
    assert report.status is GoalStatus.ACHIEVED, report.reason
    failed = _failed(report, cause)
    assert str(report.actions[failed]) == "ReleaseAside(robot_1, cookie_box_2, display_1, coffee_can_1, coffee_can_1)"
    after = executor.after(report, failed)
    assert after["no_release"] == {("cookie_box_2", "display_1")}  # from the base target onto the place
    assert after["unreachable_from"] == set() and "cookie_box_2" in after["located"]  # held: not forgotten
    assert after["base_near"] == (set() if cause is Cause.OUT_OF_REACH else {("robot_1", "cookie_box_2")})
    assert after["moved_for"] == set()  # the target was found: nobody looks behind the occluder
    # the next plan sets the held occluder down from another base target, then goes on with the target
    plan = _strs(report.plans[-1].actions)
    assert sum(a.startswith("ReleaseAside(robot_1, cookie_box_2, ") for a in plan) == 1
    assert not any(a.startswith("PickObject(robot_1, cookie_box_2") for a in plan)
    assert plan[-2:] == ["MoveBase(robot_1, coffee_can_1, counter_1)", "ReleaseObject(robot_1, coffee_can_1, counter_1)"]
    assert kb.ask("no_release", "T", "F") == []  # the released occluder made it stale


def test_release_failed_with_the_item_dropped_forgets_its_pose_and_looks_again(planner):
    def drop(executor, action, outcome):  # the can slips out of the hand back onto the display
        if action.name == "ReleaseObject" and not outcome.success:
            spot, cls = Spot("display_1", 1, 0.3), class_of_id("coffee_can_1")
            executor.truth["coffee_can_1"] = spot
            executor.kb.released("coffee_can_1", HAND, executor.tick())
            executor.kb.perceive("coffee_can_1", cls, world_pose(spot, SIZES[cls]), SIZES[cls], time=executor.tick())

    fail = {("ReleaseObject", "coffee_can_1"): [(Cause.RELEASE_FAILED, ())]}
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)}, fail=fail, on_action=drop)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED, report.reason
    failed = _failed(report, Cause.RELEASE_FAILED)
    after = executor.after(report, failed)
    assert "coffee_can_1" not in after["located"]  # its pose is unknown: FindObj again
    assert after["no_release"] == set()  # not in the hand: not a release to avoid
    assert plan_names(report.plans[1]) == ["MoveBase", "FindObj", "MoveBase", "PickObject", "MoveBase", "ReleaseObject"]
    assert str(report.plans[1].actions[1]) == "FindObj(robot_1, coffee_can_1, display_1)"
    assert kb.ask("on_physical", "coffee_can_1", "counter_1") == [{}]


def test_a_failed_pick_forgets_the_pose_and_the_base_pose(planner):
    cause = Cause.NOT_FOUND
    executor, report = _order_with_one_failed_pick(planner, cause)
    after = executor.after(report, _failed(report, cause))
    assert "coffee_can_1" not in after["located"] and after["base_near"] == set()
    assert after["not_found"] == set()  # only FindObj tells not_found
    assert plan_names(report.plans[1])[:2] == ["FindObj", "MoveBase"]


def test_a_slipped_grasp_keeps_the_pose_the_tmi_saw_again_and_forgets_the_base_pose(planner):
    # after GRASP_LOST the TMI has looked where the item stood (tmi/actions/pick.py): the
    # pose it told is kept, the base moves closer again, no FindObj first
    executor, report = _order_with_one_failed_pick(planner, Cause.GRASP_LOST)
    after = executor.after(report, _failed(report, Cause.GRASP_LOST))
    assert "coffee_can_1" in after["located"] and after["base_near"] == set()
    assert plan_names(report.plans[1])[:2] == ["MoveBase", "PickObject"]


def test_not_found_at_find_tells_not_found_and_looks_in_storage(planner):
    kb, executor = _world({"coffee_can_1": Spot("storage_1", 1, 0.15)})
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    after = executor.after(report, _failed(report, Cause.NOT_FOUND))
    assert after["not_found"] == {("coffee_can_1", "display_1")}
    assert _strs(report.plans[1].actions)[:2] == ["MoveBase(robot_1, display_1, storage_1)",
                                                   "FindObj(robot_1, coffee_can_1, storage_1)"]


def test_base_blocked_twice_detours_then_tells_base_blocked(planner):
    fail = {("MoveBase", "coffee_can_1"): [(Cause.BASE_BLOCKED, ())] * 2}
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)}, fail=fail)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED, report.reason
    blocked = [i for i, o in enumerate(report.outcomes) if o.cause is Cause.BASE_BLOCKED]
    assert [executor.after(report, i)["base_blocked"] for i in blocked] == [set(), set()]  # retried, then detoured
    # the plan after the second failure still says coffee_can_1; the manager stands at the detour
    assert str(report.plans[-1].actions[0]) == "MoveBase(robot_1, display_1, coffee_can_1)"
    assert str(report.actions[blocked[-1] + 1]) == "MoveBase(robot_1, display_1, display_1)"
    assert kb.ask("base_blocked", "R", "T") == []


# -- a domain of the user's own ----------------------------------------------------------

def _domain_copy(tmp_path: Path, name: str = "fulfillment", *, pddl=None, annotations=None, recovery=None) -> Path:
    """domains/pddl/<name> copied to tmp_path, with PDDL text edits and YAML edits (functions)."""
    folder = tmp_path / name
    shutil.copytree(PDDL_DIR / name, folder)
    text = (folder / "domain.pddl").read_text()
    for old, new in (pddl or {}).items():
        assert old in text
        text = text.replace(old, new)
    (folder / "domain.pddl").write_text(text)
    if annotations is not None:
        notes = yaml.safe_load((folder / "annotations.yaml").read_text())
        annotations(notes)
        (folder / "annotations.yaml").write_text(yaml.safe_dump(notes))
    if recovery is not None:
        data = yaml.safe_load((folder / "recovery.yaml").read_text())
        recovery(data)
        (folder / "recovery.yaml").write_text(yaml.safe_dump(data))
    return folder / "domain.pddl"


LOCATE = {  # FindObj renamed, its parameters renamed and reordered: place, item, robot
    "(:action FindObj\n    :parameters (?r - robot ?i - item ?p - place)\n"
    "    :precondition (and (robot_at ?r ?p) (candidate ?i ?p) (next_in_way ?i ?i))\n"
    "    :effect (and (located ?i ?p) (can_approach ?i)))":
    "(:action LocateItem\n    :parameters (?where - place ?thing - item ?who - robot)\n"
    "    :precondition (and (robot_at ?who ?where) (candidate ?thing ?where) (next_in_way ?thing ?thing))\n"
    "    :effect (and (located ?thing ?where) (can_approach ?thing)))"}


def _locate_note(notes):
    del notes["FindObj"]
    notes["LocateItem"] = {"say": "I am looking for {thing} on {where}"}


def _locate_entry(data):
    del data["actions"]["FindObj"]
    data["actions"]["LocateItem"] = {"kind": "find", "params": {"robot": "who", "item": "thing", "place": "where"}}


class Locating(Watching):
    def _LocateItem(self, action, where, item, robot):
        return self._FindObj(action, robot, item, where)


def test_a_new_action_reacts_by_its_parameter_names(tmp_path, engine):
    """An operator the manager has never heard of, with its arguments in another order."""
    path = _domain_copy(tmp_path, pddl=LOCATE, annotations=_locate_note, recovery=_locate_entry)
    kb = make_kb({"coffee_can_1": "display_1"})
    executor = Locating(kb, {"coffee_can_1": Spot("storage_1", 1, 0.15)})
    manager = TaskManager(kb, executor, planner=TaskPlanner(path, engine=engine, time_limit=20.0))
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.ACHIEVED, report.reason
    failed = _failed(report, Cause.NOT_FOUND)
    assert str(report.actions[failed]) == "LocateItem(display_1, coffee_can_1, robot_1)"
    assert executor.after(report, failed)["not_found"] == {("coffee_can_1", "display_1")}
    assert "LocateItem(storage_1, coffee_can_1, robot_1)" in _strs(report.actions)


def test_replan_false_ends_the_goal_at_that_failure(tmp_path):
    def no_retry(data):
        data["reactions"]["pick"]["GRASP_LOST"] = {"tell": ["forget_pose"], "replan": False}

    path = _domain_copy(tmp_path, recovery=no_retry)
    kb, executor = _world({"coffee_can_1": Spot("display_1", 1, 0.0)},
                          fail={("PickObject", "coffee_can_1"): [(Cause.GRASP_LOST, ())]})
    manager = TaskManager(kb, executor, planner=TaskPlanner(path, engine="pyperplan"))
    manager.order("CoffeeCan")
    [report] = manager.run()
    assert report.status is GoalStatus.FAILED and report.replans == 0
    assert report.reason == "no recovery from GRASP_LOST at PickObject(robot_1, coffee_can_1, display_1)"
    assert kb.ask("located", "coffee_can_1") == []  # the steps ran before the goal ended


# -- the file is checked at load ---------------------------------------------------------

def _set(path: list, value):
    def edit(data):
        node = data
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return edit


BAD = [
    (_set(["reactions", "pick", "OUT_OF_RECH"], ["unreachable_from"]), r"reactions\.pick\.OUT_OF_RECH: unknown cause.*OUT_OF_REACH"),
    (_set(["actions", "PickObjekt"], {"kind": "pick"}), r"(?i)actions\.PickObjekt: unknown action.*PickObject"),
    (_set(["actions", "PickObject", "params", "item"], "x"), r"actions\.PickObject\.params\.item: 'x' is not a parameter.*r, i, p"),
    (_set(["actions", "PickObject", "params", "itme"], "i"), r"actions\.PickObject\.params: unknown field\(s\) itme"),
    (_set(["actions", "ReleaseAside", "params", "target"], "t"), r"actions\.ReleaseAside\.params\.target: 't' is not passed"),
    (_set(["reactions", "pick", "NO_GRASP"], ["forget_it"]), r"reactions\.pick\.NO_GRASP\.tell: unknown step 'forget_it'"),
    (_set(["reactions", "move", "BASE_BLOCKED"], ["not_found"]), r"reactions\.move\.BASE_BLOCKED: step 'not_found' needs.*item, place"),
    (_set(["reactions", "grab"], {}), r"reactions\.grab: no action has kind 'grab'"),
    (_set(["reactions", "pick", "GRASP_LOST"], {"tell": [], "replan": "yes"}), r"reactions\.pick\.GRASP_LOST\.replan: expected true or false"),
    (_set(["reactions", "find", "NOT_FOUND"], {"tel": ["not_found"]}), r"reactions\.find\.NOT_FOUND: unknown field\(s\) tel"),
]


@pytest.mark.parametrize("edit, message", BAD)
def test_a_bad_recovery_file_names_the_field(tmp_path, edit, message):
    path = _domain_copy(tmp_path, recovery=edit)
    with pytest.raises(DomainError, match=message) as error:
        load_recovery(load_domain(path))
    assert str(path.parent / "recovery.yaml") in str(error.value)


def test_the_manager_refuses_a_bad_recovery_file(tmp_path):
    path = _domain_copy(tmp_path, recovery=_set(["reactions", "pick", "OUT_OF_RECH"], []))
    kb = make_kb({})
    with pytest.raises(DomainError, match=r"recovery\.yaml: reactions\.pick\.OUT_OF_RECH: unknown cause"):
        TaskManager(kb, ScriptedExecutor(kb, {}), planner=TaskPlanner(path, engine="pyperplan"))


def test_every_step_has_an_implementation_and_both_domains_load():
    assert [s for s in STEPS if not callable(getattr(Reactor, f"_{s}", None))] == []
    fulfillment, tabletop = (load_recovery(load_domain(name)) for name in ("fulfillment", "tabletop"))
    assert fulfillment.mobile and not tabletop.mobile
    aside = tabletop.roles["ReleaseAside"]  # (r o p dest i next): the beneficiary is the fifth
    assert (aside.kind, aside.index["item"], aside.index["beneficiary"]) == ("relocate", 1, 4)


def test_a_hider_let_go_off_target_while_set_aside_uncovers_what_it_hid(planner):
    """The relocation for a not-found item fails after the hand let the hider go (it fell
    beside its slot): it has left the spot it hid, so the item is looked for there again
    (not_found retracted) before anything else is moved (tabletop 1107: the next hider was
    moved instead, fell to the floor, and the removals ran out)."""
    truth = {"coffee_can_1": Spot("display_1", 0, 0.0, x=-0.05), "snack_can_1": Spot("display_1", 0, 0.0, x=0.1)}

    def fall_beside(executor, action, outcome):
        if action.name == "ReleaseAside" and not outcome.success:
            spot, cls = Spot("display_1", 0, 0.3), class_of_id("snack_can_1")
            executor.truth["snack_can_1"] = spot
            executor.kb.released("snack_can_1", HAND, executor.tick())
            executor.kb.perceive("snack_can_1", cls, world_pose(spot, SIZES[cls]), SIZES[cls], time=executor.tick())

    kb, executor = _world(truth, fail={("ReleaseAside", "snack_can_1"): [(Cause.RELEASE_FAILED, ())]},
                          on_action=fall_beside)
    kb.perceive("snack_can_1", None, world_pose(truth["snack_can_1"], SIZES["SnackCan"]), SIZES["SnackCan"], time=1.0)
    for place in ("display_1", "storage_1"):           # looked for where it is likely: not seen
        kb.tell("not_found", "coffee_can_1", place)
    manager = TaskManager(kb, executor, planner=planner)
    manager.order("CoffeeCan")
    [report] = manager.run(until_idle=False)
    assert report.status is GoalStatus.ACHIEVED, report.reason
    failed = _failed(report, Cause.RELEASE_FAILED)
    assert str(report.actions[failed]).startswith("ReleaseAside(robot_1, snack_can_1, display_1, ")
    before, after = executor.seen[failed], executor.after(report, failed)
    assert ("coffee_can_1", "display_1") in before["not_found"]
    assert ("coffee_can_1", "display_1") not in after["not_found"]       # look there again
    assert ("snack_can_1", "coffee_can_1") in after["moved_for"]         # and never move it for it again
    following = [str(a) for a in report.actions[failed + 1:] if a.name != "MoveBase"]
    assert following[0] == "FindObj(robot_1, coffee_can_1, display_1)"
