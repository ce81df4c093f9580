"""The Task Manager: goals with priorities, plan-execute-observe, failure causes into the KB.

Goals wait in a queue ordered by priority, then by arrival (FIFO): a customer order
posted while the robot replenishes is served first and replenishment resumes; an
order posted during another order waits behind it (paper IV.D.1). Preemption is
checked between actions, so goals posted from inside the executor are honoured at
the next action boundary.

Every plan starts from ``planners.state.symbolic_state(kb)``. When an action fails,
the cause is written into the KB (``not_found``, ``occludes``, ``unreachable_from``,
a forgotten pose) and the goal is replanned from the updated state. An item not found
anywhere it may be is looked for behind the items that may hide it (KB ``may_hide``):
each is moved aside once (told ``moved_for``), the stale ``not_found`` is retracted and
the item is looked for again, at most ``max_uncover`` times; then the give-up rule.

An occluder that cannot be set down aside where it came from (``ReleaseAside`` fails
while it is still held) is told ``no_release(base target, place)`` and the next plan
puts it anywhere else with space (another slot from the furniture front, the storage,
the counter); the goal goes on with the target. A base target the base fails to reach
twice (``BASE_BLOCKED``) is approached from the other side of the pair item / its
furniture front; when that fails too it is told ``base_blocked(robot, target)``, it leaves
the approachable targets, and the goal is replanned or given up with the reason.
Both kinds of told facts last for the goal only.
"""

from __future__ import annotations

import enum
import itertools
import time
from dataclasses import dataclass, field
from typing import Any

from kb.errors import DomainError, PlanNotFound
from planners.actions import Action, Cause, Executor, Outcome
from planners.state import BASE_BLOCKED, BASE_NEAR, MAX_UNCOVER, MOVED_FOR, NO_RELEASE, storage_places, symbolic_state
from planners.task import Plan, SymbolicState, TaskPlanner, check_name, parse_goal

ORDER_PRIORITY = 10
REPLENISH_PRIORITY = 1
_ITEM_ACTIONS = {"FindObj", "PickObject", "ReleaseObject", "ReleaseAside"}
_RELEASES = {"ReleaseObject", "ReleaseAside"}
BASE_BLOCKED_TRIES = 2  # BASE_BLOCKED on one base target this often: approach it another way


class GoalStatus(enum.Enum):
    PENDING = "pending"
    RUNNING = "running"
    ACHIEVED = "achieved"
    GAVE_UP = "gave_up"  # a give-up rule ended the goal (robot sent back home)
    FAILED = "failed"  # too many replans or no plan without a give-up rule


@dataclass
class Goal:
    """A PDDL goal formula with a priority; ``item`` is the ordered/restocked item, if any."""

    formula: str
    priority: int = ORDER_PRIORITY
    kind: str = "order"  # "order" | "replenish" | other user kinds
    name: str = ""
    item: str | None = None
    cls: str | None = None
    seq: int = 0


@dataclass
class GoalReport:
    """What happened to one goal: status, executed actions with outcomes, failures, replans."""

    goal: Goal
    status: GoalStatus = GoalStatus.PENDING
    outcomes: list[Outcome] = field(default_factory=list)
    failures: list[Outcome] = field(default_factory=list)
    plans: list[Plan] = field(default_factory=list)
    replans: int = 0
    preempted: int = 0
    reason: str = ""
    timings: dict[str, float] = field(default_factory=lambda: {"kb": 0.0, "task": 0.0, "execution": 0.0})

    @property
    def actions(self) -> list[Action]:
        return [o.action for o in self.outcomes]

    @property
    def success(self) -> bool:
        return self.status is GoalStatus.ACHIEVED


@dataclass
class _Running:
    goal: Goal
    report: GoalReport
    remaining: list[Action] | None = None


class TaskManager:
    """Manages goals for one robot and drives an ``Executor`` through plans.

    Parameters: ``kb`` the KnowledgeBase; ``executor`` anything with ``execute(action)``;
    ``planner`` a TaskPlanner or an engine name; ``mode`` "offline" (plan the whole goal,
    replan on failure) or "online" (replan after every action); ``max_replans`` per goal;
    ``home`` where orders are delivered and the robot returns on give-up; ``display``
    the shelf the replenishment rule keeps stocked; ``max_uncover`` how many items that may
    hide a not-found item are moved aside to look behind them, per item (KB ``may_hide``).
    """

    def __init__(
        self,
        kb: Any,
        executor: Executor,
        *,
        planner: TaskPlanner | str = "fast-downward",
        mode: str = "offline",
        max_replans: int = 8,
        robot: str = "robot_1",
        home: str = "counter_1",
        display: str = "display_1",
        max_uncover: int = MAX_UNCOVER,
    ):
        if mode not in ("offline", "online"):
            raise DomainError(f"Unknown mode {mode!r}; expected 'offline' or 'online'")
        self.kb = kb
        self.executor = executor
        self.planner = planner if isinstance(planner, TaskPlanner) else TaskPlanner(engine=planner)
        self.mode = mode
        # A domain without MoveBase is for a fixed-base arm (the tabletop platform).
        self.mobile = any(action.name.lower() == "movebase" for action in self.planner.domain.problem.actions)
        self.max_replans = max_replans
        self.max_uncover = int(max_uncover)
        self.robot, self.home, self.display = robot, home, display
        self.queue: list[_Running] = []
        self.current: _Running | None = None
        self.reports: list[GoalReport] = []
        self._seq = itertools.count()
        self._base_failures: dict[str, int] = {}  # base target -> BASE_BLOCKED count (this goal)
        self._detour: dict[str, str] = {}  # blocked base target -> the target stood at instead
        self._detoured: str | None = None  # the symbolic target of the last detoured MoveBase
        self._declare_told()

    def _declare_told(self) -> None:
        """Facts the TM tells the KB (failure causes, base close to an item)."""
        for name in (BASE_NEAR, MOVED_FOR, NO_RELEASE, BASE_BLOCKED, "not_found", "unreachable_from", "occludes"):
            try:
                self.kb.declare_told(name, 2)
            except Exception:  # already declared / computed by a rule that accepts told facts
                pass

    # -- goals -------------------------------------------------------------------------

    def post_goal(self, goal: Goal | str, priority: int | None = None, *, kind: str = "order", name: str = "") -> Goal:
        """Queue a goal by priority (FIFO among equals); returns the queued Goal."""
        if isinstance(goal, str):
            goal = Goal(goal, ORDER_PRIORITY if priority is None else priority, kind, name)
        elif priority is not None:
            goal.priority = priority
        parse_goal(goal.formula, self.planner.domain, self._state().objects)  # reject bad goals now
        goal.seq = next(self._seq)
        goal.name = goal.name or f"{goal.kind}_{goal.seq}"
        entry = _Running(goal, GoalReport(goal))
        self.queue.append(entry)
        self.queue.sort(key=lambda e: (-e.goal.priority, e.goal.seq))
        return goal

    def order(self, cls: str, *, to: str | None = None, priority: int = ORDER_PRIORITY) -> Goal:
        """Order an item of class ``cls`` delivered to ``to`` (default: home counter)."""
        to = check_name(to or self.home, "destination")
        item = self._resolve(cls, to)
        goal = Goal(f"(on {item} {to})", priority, "order", f"order_{cls}_{item}", item=item, cls=cls)
        return self.post_goal(goal)

    def _resolve(self, cls: str, to: str, exclude: set[str] = frozenset()) -> str:
        """An instance of ``cls`` not delivered yet, not already wanted; located ones first."""
        instances = sorted(self.kb.individuals(cls=cls))
        items = set(self.kb.individuals(cls="Item"))
        wanted = {e.goal.item for e in self._entries()} | set(exclude)
        delivered = {a["I"] for a in self.kb.ask("on_physical", "I", to)}
        held = {a["I"] for a in self.kb.ask("grasped_by", "I", "H")}
        free = [i for i in instances if i in items and i not in wanted | delivered | held]
        if not free:
            raise DomainError(f"No {cls} available to order (instances: {instances}; delivered/wanted: {sorted(wanted | delivered)})")
        located = {a["I"] for a in self.kb.ask("located", "I")}
        return sorted(free, key=lambda i: (i not in located, i))[0]

    def check_replenishment(self) -> list[Goal]:
        """Post a restock goal for each item class the storage has but the display lacks."""
        places = sorted(self.kb.individuals(cls="Furniture"))
        storages = storage_places(self.kb, places)
        state = self._state()
        on_display = {i for i in state.objects if state.holds("on", i, self.display) or state.holds("candidate", i, self.display)}
        shown = {self.kb.class_of(i) for i in on_display}
        wanted = {e.goal.item for e in self._entries()}
        # A restock that failed once is not retried on its own: the rule would post it
        # again at every idle moment and the robot would loop on the same failure.
        failed = {r.goal.item for r in self.reports if r.goal.kind == "replenish" and not r.success}
        posted: list[Goal] = []
        for item in sorted(state.of_type("item")):
            cls = self.kb.class_of(item)
            in_storage = any(state.holds("on", item, s) or state.holds("candidate", item, s) for s in storages)
            if cls in shown or not in_storage or item in wanted | failed:
                continue
            goal = Goal(f"(on {item} {self.display})", REPLENISH_PRIORITY, "replenish", f"replenish_{cls}", item=item, cls=cls)
            posted.append(self.post_goal(goal))
            shown.add(cls)
        return posted

    def _entries(self) -> list[_Running]:
        return self.queue + ([self.current] if self.current else [])

    # -- the executive -----------------------------------------------------------------

    def run(self, until_idle: bool = True, max_steps: int = 500) -> list[GoalReport]:
        """Serve goals until the queue is empty (and, with ``until_idle``, no restock is due)."""
        finished: list[GoalReport] = []
        for _ in range(max_steps):
            if self.current is None:
                if not self.queue and until_idle:
                    self.check_replenishment()
                if not self.queue:
                    break
                self.current = self.queue.pop(0)
                self.current.report.status = GoalStatus.RUNNING
            done = self._step(self.current)
            if done:
                self._goal_done()
                finished.append(self.current.report)
                self.reports.append(self.current.report)
                self.current = None
            else:
                self._maybe_preempt()
        return finished

    def _goal_done(self) -> None:
        """Forget what was told about releases and base targets for the finished goal."""
        for name in (NO_RELEASE, BASE_BLOCKED):
            try:
                self.kb.retract(name, "A", "B")
            except Exception:
                pass
        self._base_failures.clear()
        self._detour.clear()
        self._detoured = None

    def _maybe_preempt(self) -> None:
        """Between actions: a strictly higher-priority goal takes over; the current one waits."""
        if self.queue and self.current and self.queue[0].goal.priority > self.current.goal.priority:
            self.current.report.preempted += 1
            self.current.remaining = None  # the world will have changed: replan on resume
            self.queue.append(self.current)
            self.queue.sort(key=lambda e: (-e.goal.priority, e.goal.seq))
            self.current = None

    def _step(self, entry: _Running) -> bool:
        """Plan if needed, then execute one action. Returns True when the goal is finished."""
        report = entry.report
        if not entry.remaining:
            plan = self._plan(entry)
            if plan is None:
                return True
            if not plan.actions:
                report.status = GoalStatus.ACHIEVED
                return True
            entry.remaining = list(plan.actions)
        action = entry.remaining.pop(0)
        outcome = self._execute(action, report)
        if outcome.success:
            if self.mode == "online":
                entry.remaining = None
            return False
        report.failures.append(outcome)
        self._record_failure(outcome)
        entry.remaining = None
        report.replans += 1
        if report.replans > self.max_replans:
            report.status = GoalStatus.FAILED
            report.reason = f"gave up after {self.max_replans} replans; last failure {outcome.action}: {outcome.cause}"
            return True
        return False

    def _state(self, report: GoalReport | None = None) -> SymbolicState:
        started = time.perf_counter()
        state = symbolic_state(self.kb, self.robot, mobile=self.mobile, max_uncover=self.max_uncover)
        if report is not None:
            report.timings["kb"] += time.perf_counter() - started
        return state

    def _plan(self, entry: _Running) -> Plan | None:
        """A plan for the goal from the KB state; on PlanNotFound apply the give-up rules."""
        report = entry.report
        state = self._state(report)
        started = time.perf_counter()
        try:
            plan = self.planner.plan(state, entry.goal.formula)
        except PlanNotFound as error:
            report.timings["task"] += time.perf_counter() - started
            return self._give_up(entry, state, error)
        report.timings["task"] += time.perf_counter() - started
        if plan.actions:
            report.plans.append(plan)
        return plan

    def _give_up(self, entry: _Running, state: SymbolicState, error: PlanNotFound) -> None:
        """No plan: the item is nowhere left to look -> back home, empty-handed, say why."""
        report, item = entry.report, entry.goal.item or self._sought_item(entry.goal, state)
        searched = sorted(a["F"] for a in self.kb.ask("not_found", item, "F")) if item else []
        if item and searched:
            report.reason = f"{item} not found at {', '.join(searched)}"
            moved = sorted(a["X"] for a in self.kb.ask(MOVED_FOR, "X", item))
            if moved:
                report.reason += f" (also looked behind {', '.join(moved)})"
        else:
            report.reason = f"no plan for {entry.goal.formula}: {error.status}"
            blocked = sorted(a["T"] for a in self.kb.ask(BASE_BLOCKED, self.robot, "T"))
            if blocked:
                report.reason += f" (the base cannot reach {', '.join(blocked)})"
        report.status = GoalStatus.GAVE_UP if searched else GoalStatus.FAILED
        self._return_home(report)
        return None

    def _sought_item(self, goal: Goal, state: SymbolicState) -> str | None:
        """The first item a goal formula names that is neither held nor located (searched for)."""
        try:
            atoms = parse_goal(goal.formula, self.planner.domain, state.objects)
        except DomainError:
            return None
        for atom in atoms:
            for name in atom[1:]:
                if state.objects.get(name) == "item" and not state.holds("holding", name) \
                        and not any(f[0] == "on" and f[1] == name for f in state.facts):
                    return name
        return None

    def _return_home(self, report: GoalReport) -> None:
        """Plan and run `(robot_at robot home) (hand_empty robot)`; failures are only recorded."""
        formula = f"(and (robot_at {self.robot} {self.home}) (hand_empty {self.robot}))"
        for _ in range(self.max_replans + 1):
            try:
                plan = self.planner.plan(self._state(report), formula)
            except PlanNotFound:
                report.reason += "; could not return home"
                return
            if not plan.actions:
                return
            for action in plan.actions:
                outcome = self._execute(action, report)
                if not outcome.success:
                    report.failures.append(outcome)
                    self._record_failure(outcome)
                    break

    def _execute(self, action: Action, report: GoalReport) -> Outcome:
        symbolic = None
        if action.name == "MoveBase" and action.args[2] in self._detour:
            # this base target was blocked: stand at the other one of the pair instead
            symbolic = action.args[2]
            action = Action(action.name, (*action.args[:2], self._detour[symbolic]), action.annotation)
        self._detoured = symbolic if action.name == "MoveBase" else self._detoured
        started = time.perf_counter()
        outcome = self.executor.execute(action)
        report.timings["execution"] += time.perf_counter() - started
        report.outcomes.append(outcome)
        if outcome.success and action.name == "MoveBase":
            self._base_moved(action.args[0], action.args[2])
        if outcome.success and action.name in _RELEASES:
            self._released(action)
        if outcome.success and action.name == "ReleaseAside":  # relocated: no longer in the way
            self._uncovered(action.args[1], action.args[-2], action.args[2])
        return outcome

    def _released(self, action: Action) -> None:
        """A released item stands where the geometry says: told occlusions by it are stale,
        and so are the failed releases of the hand (they were about the held item)."""
        for name, args in (("occludes", (action.args[1], "T")), (NO_RELEASE, ("T", "F"))):
            try:
                self.kb.retract(name, *args)
            except Exception:  # nothing told: the occlusion was computed from geometry
                pass

    def _uncovered(self, blocker: str, item: str, place: str) -> None:
        """``blocker`` was moved aside while ``item`` is not found at ``place``: the item may
        be visible now, so not_found is stale (look again); each blocker is moved once per item."""
        if self.kb.ask("located", item) or not self.kb.ask("not_found", item, place):
            return
        self.kb.tell(MOVED_FOR, blocker, item)
        self.kb.retract("not_found", item, place)

    # -- failure causes into the KB ----------------------------------------------------

    def _base_moved(self, robot: str, to: str) -> None:
        """Keep the told base_near(robot, item) fact in step with the base."""
        self._forget_base_near(robot)
        if to in set(self.kb.individuals(cls="Item")):
            self.kb.tell(BASE_NEAR, robot, to)

    def _forget_base_near(self, robot: str) -> None:
        for answer in self.kb.ask(BASE_NEAR, robot, "I"):
            self.kb.retract(BASE_NEAR, robot, answer["I"])

    def _record_failure(self, outcome: Outcome) -> None:
        """Write why an action failed into the KB so the next plan differs (DESIGN step 5).

        NOT_FOUND at FindObj -> not_found(item, place): that place leaves the candidates.
        BLOCKED_BY -> occludes(obj, item) for each blocking object: relocation is planned.
        OUT_OF_REACH -> unreachable_from(item, place) and the base is no longer "close": a MoveBase closer.
        GRASP_LOST / NO_GRASP / MOTION_FAILED / NOT_FOUND at a pick -> the item's pose is stale:
        forget it (FindObj again) and the base pose (MoveBase closer again), Figure 17b.
        RELEASE_FAILED -> the item's pose is unknown: forget it.  BASE_BLOCKED -> retried.
        """
        action, cause = outcome.action, outcome.cause
        robot = action.args[0]
        item = action.args[1] if action.name in _ITEM_ACTIONS else None
        place = action.args[2] if action.name in _ITEM_ACTIONS else None
        if item and not outcome.success and self._tried_hider(action, cause, item):
            pass  # counted against the removals for the hidden item; the item's own fact follows
        if action.name == "MoveBase" and cause is Cause.BASE_BLOCKED:
            self._base_blocked(robot, action.args[2])
            return
        if self._detoured and cause is Cause.OUT_OF_REACH:  # the detour does not reach either
            self.kb.tell(BASE_BLOCKED, robot, self._detoured)
            self._detour.pop(self._detoured, None)
        if action.name in _RELEASES and self._holds(item) and cause is not Cause.GRASP_LOST:
            # still in the hand: not from here onto there; the next plan sets it down elsewhere
            self.kb.tell(NO_RELEASE, self._base_target(robot), place)
            if cause is Cause.OUT_OF_REACH:
                self._forget_base_near(robot)
            return
        if cause is Cause.NOT_FOUND and action.name == "FindObj":
            self.kb.tell("not_found", item, place)
        elif cause is Cause.BLOCKED_BY and item:
            for blocker in outcome.objects:
                if blocker != item:
                    self.kb.tell("occludes", blocker, item)
        elif cause is Cause.OUT_OF_REACH:
            if item:
                self.kb.tell("unreachable_from", item, place)
            self._forget_base_near(robot)
        elif action.name == "PickObject" or cause is Cause.GRASP_LOST:
            if item and not self._holds(item):
                self.kb.forget_pose(item)
            self._forget_base_near(robot)
        elif cause is Cause.RELEASE_FAILED and item and not self._holds(item):
            self.kb.forget_pose(item)

    def _base_target(self, robot: str) -> str:
        """The symbolic base target the robot stands at: close to an item, or a furniture front."""
        near = [a["I"] for a in self.kb.ask(BASE_NEAR, robot, "I")]
        if near:
            return near[0]
        at = sorted(a["F"] for a in self.kb.ask("robot_at", robot, "F"))
        return at[0] if at else f"{robot}_start"

    def _base_blocked(self, robot: str, target: str) -> None:
        """BASE_BLOCKED on ``target`` (the one driven to): once more unchanged (base slip),
        then from the other target of the pair item / furniture front, then never again."""
        self._base_failures[target] = self._base_failures.get(target, 0) + 1
        if self._base_failures[target] < BASE_BLOCKED_TRIES:
            return
        detoured = [t for t, alt in self._detour.items() if alt == target]
        if detoured:  # the detour is blocked too
            for symbolic in detoured:
                self.kb.tell(BASE_BLOCKED, robot, symbolic)
                self._detour.pop(symbolic)
            self.kb.tell(BASE_BLOCKED, robot, target)
            return
        alternative = self._alternative_target(target)
        if alternative and self._base_failures.get(alternative, 0) < BASE_BLOCKED_TRIES:
            self._detour[target] = alternative
        else:
            self.kb.tell(BASE_BLOCKED, robot, target)

    def _alternative_target(self, target: str) -> str | None:
        """An item's furniture front, or a furniture's located item (the goal's item first)."""
        places = set(self.kb.individuals(cls="Furniture"))
        located = {a["I"] for a in self.kb.ask("located", "I")}
        if target not in places:
            on = sorted(a["F"] for a in self.kb.ask("on_physical", target, "F") if a["F"] in places)
            return on[0] if on else None
        wanted = self.current.goal.item if self.current else None
        items = sorted((a["I"] for a in self.kb.ask("on_physical", "I", target) if a["I"] in located),
                       key=lambda i: (i != wanted, i))
        return items[0] if items else None

    def _tried_hider(self, action: Action, cause: Cause | None, item: str) -> bool:
        """A pick that cannot work (NO_GRASP) or a failed move aside of an item moved to look
        behind it for a hidden item: it counts as tried (told moved_for), so the next plan
        tries another item or gives up instead of retrying it."""
        if not (action.name == "ReleaseAside" or action.name == "PickObject" and cause is Cause.NO_GRASP):
            return False
        hidden = [action.args[-2]] if action.name == "ReleaseAside" else \
            [a["T"] for a in self.kb.ask("may_hide", item, "T")]
        tried = False
        for target in hidden:
            if target != item and not self.kb.ask("located", target) and self.kb.ask("not_found", target, "F"):
                self.kb.tell(MOVED_FOR, item, target)
                tried = True
        return tried

    def _holds(self, item: str) -> bool:
        return bool(self.kb.ask("grasped_by", item, "H"))
