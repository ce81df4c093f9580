"""The Task Manager: goals with priorities, plan-execute-observe, failure causes into the KB.

Goals wait in a queue ordered by priority, then by arrival (FIFO): a customer order
posted while the robot replenishes is served first and replenishment resumes; an
order posted during another order waits behind it (paper IV.D.1). Preemption is
checked between actions, so goals posted from inside the executor are honoured at
the next action boundary.

Every plan starts from ``planners.state.symbolic_state(kb)``. When an action fails,
the cause is written into the KB (``not_found``, ``occludes``, ``unreachable_from``,
a forgotten pose) and the goal is replanned from the updated state. Which facts each
cause tells for each action role (move, find, pick, release, relocate) is data: the
``recovery.yaml`` beside the PDDL domain (``planners.reactions.table``), carried out by
``planners.reactions.reactor.Reactor``; nothing here names an action. An item not found
anywhere it may be is looked for behind the items that may hide it (KB ``may_hide``):
each is moved aside once (told ``moved_for``), the stale ``not_found`` is retracted and
the item is looked for again, at most ``max_uncover`` times (a hider that slipped from the hand counts as
tried: recovery.yaml's ``moved_for_hidden``); then the give-up rule. A look that did not see
the item is a step of the search, not a replan (``_search_look``): the search bounds itself.

An occluder that cannot be set down aside where it came from (``ReleaseAside`` fails
while it is still held) is told ``no_release(base target, place)`` and the next plan
puts it anywhere else with space (another slot from the furniture front, the storage,
the counter); the goal goes on with the target. A base target the base fails to reach
twice (``BASE_BLOCKED``) is approached from the other side of the pair item / its
furniture front; when that fails too it is told ``base_blocked(robot, target)``, it leaves
the approachable targets, and the goal is replanned or given up with the reason.
Both kinds of told facts last for the goal only.

Every told fact the domain's ``lifecycle`` names also ends when the world shows it stale: an
item it is about was moved by the robot or seen elsewhere (``planners.reactions.lifecycle``).

An attempt (action, cause, blamed objects, base location) that failed twice while nothing
was moved is not replanned a third time (``planners.reactions.attempts``), base moves
included: an order of a class takes
another instance, any other goal is given up at once with the cause (``planners.reactions.giving_up``).
Looking achieves no goal (FindObj makes an item located, never ``on``); after a look the
goal is checked again, so an item seen where it is wanted is not carried there.
An item too wide for the gripper is known from its size before any try, and is never
planned to be moved.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass
from typing import Any, Callable

from core.errors import DomainError, OptionError, PlanNotFound, shown
from planners.actions import Action, Cause, Executor, Outcome
from planners.reactions.attempts import AttemptLog
from planners.reactions.giving_up import GivingUp
from planners.replenish import Replenishing
from planners.goal_check import check_goal_text
from planners.goals import ORDER_PRIORITY, Goal, GoalReport, GoalStatus, check_priority
from planners.reactions.reactor import Reactor
from planners.reactions.table import FIND, MOVE, Reaction, load_recovery
from planners.state import DEFAULT_MAX_UNCOVER, symbolic_state
from planners.task import Plan, SymbolicState, TaskPlanner, check_name, parse_goal


@dataclass
class RunningGoal:
    """A goal the manager holds, queued or running (``TaskManager.queue``, ``.current``):
    its report so far and, while it runs, the actions its current plan has left."""

    goal: Goal
    report: GoalReport
    remaining: list[Action] | None = None
    looks: int = 0  # looks that found nothing and were not counted as replans (``_search_look``)
    slips: int = 0  # replans after items lost from the hand, not counted against the limit (``_chance_slip``)


def _home_of(kb: Any) -> str:
    """The one furniture with the role ``home`` in the KB."""
    homes = kb.with_role("home")
    if len(homes) != 1:
        raise DomainError(f"expected one furniture with the role 'home' (told has_role(F, home)), got "
                          f"{homes or 'none'}; declare `roles: [home]` on one furniture of the scene")
    return homes[0]


class TaskManager(Replenishing, GivingUp):
    """Manages goals for one robot and drives an ``Executor`` through plans.

    Parameters: ``kb`` the KnowledgeBase; ``executor`` anything with ``execute(action)``;
    ``planner`` a TaskPlanner or an engine name; ``mode`` "offline" (plan the whole goal,
    replan on failure) or "online" (replan after every action); ``max_replans`` per goal;
    ``home`` where orders are delivered and the robot returns on give-up (default: the
    furniture the KB says ``has_role(F, home)``); the replenishment rule keeps each
    ``display`` furniture stocked from the ``storage`` ones (KB roles); ``max_uncover`` how
    many items that may hide a not-found item are moved aside to look behind them, per item
    (KB ``may_hide``); ``grip_problem(item)`` why the gripper cannot hold an item at all
    (the TMI's ``grip_problem``), None when it can.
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
        home: str | None = None,
        max_uncover: int = DEFAULT_MAX_UNCOVER,
        grip_problem: Callable[[str], str | None] | None = None,
    ):
        if mode not in ("offline", "online"):
            raise DomainError(f"Unknown mode {mode!r}; expected 'offline' or 'online'")
        self.kb = kb
        self.executor = executor
        self.planner = planner if isinstance(planner, TaskPlanner) else TaskPlanner(engine=planner)
        self.mode = mode
        # what each failure cause makes the KB told, per action role: the domain's recovery.yaml
        self.recovery = load_recovery(self.planner.domain)
        self.reactor = Reactor(kb, self.recovery)
        # A domain without a base move is for a fixed-base arm (the tabletop platform).
        self.mobile = self.recovery.mobile
        self.max_replans = max_replans
        self.max_uncover = int(max_uncover)
        self.robot, self.home = robot, home or _home_of(kb)
        # why the gripper cannot hold an item at all (its a-priori size), None if it can
        self.grip_problem = grip_problem or (lambda item: None)
        self.attempts = AttemptLog()
        self.unmovable_why: dict[str, str] = {}  # item told unmovable -> the exhausted attempt
        self.queue: list[RunningGoal] = []
        self.current: RunningGoal | None = None
        self.reports: list[GoalReport] = []
        self._seq = itertools.count()
        # rules that post goals of their own (planners.recharge.RechargeRule): ``check(manager)``
        # between actions, ``before_start(manager, goal)`` -> a goal to serve first, or None
        self.rules: list[Any] = []

    # -- goals -------------------------------------------------------------------------

    def post_goal(self, goal: Goal | str, priority: int | None = None, *, kind: str = "order", name: str = "") -> Goal:
        """Queue a goal by priority (FIFO among equals); returns the queued Goal."""
        if priority is not None:
            priority = check_priority(priority)
        for option, value in (("kind", kind), ("name", name)):
            if not isinstance(value, str) or len(value) > 200 or (option == "kind" and not value):
                raise OptionError(f"{option}: expected a {'non-empty ' if option == 'kind' else ''}string "
                                  f"(at most 200 characters), got {shown(value)}")
        if not isinstance(goal, Goal):
            check_goal_text(goal)  # DomainError naming what a goal is: not a str, empty, too long, ...
            goal = Goal(goal, ORDER_PRIORITY if priority is None else priority, kind, name)
        elif priority is not None:
            goal.priority = priority
        check_priority(goal.priority, "goal.priority")
        parse_goal(goal.formula, self.planner.domain, self._state().objects)  # reject bad goals now
        goal.seq = next(self._seq)
        goal.name = goal.name or f"{goal.kind}_{goal.seq}"
        entry = RunningGoal(goal, GoalReport(goal))
        self.queue.append(entry)
        self.queue.sort(key=lambda e: (-e.goal.priority, e.goal.seq))
        return goal

    def order(self, cls: str, *, to: str | None = None, priority: int = ORDER_PRIORITY) -> Goal:
        """Order an item of class ``cls`` delivered to ``to`` (default: home counter)."""
        priority = check_priority(priority)
        if not isinstance(cls, str) or not cls:
            raise DomainError(f"order: expected an item class name (an ontology class), got {shown(cls)}")
        to = check_name(to or self.home, "destination")
        item = self._resolve(cls, to)
        goal = Goal(f"(on {item} {to})", priority, "order", f"order_{cls}_{item}", item=item, cls=cls, to=to)
        return self.post_goal(goal)

    def free_instance(self, cls: str, to: str | None = None, exclude: set[str] = frozenset()) -> str:
        """The instance of ``cls`` an order to ``to`` would take (see ``_resolve``); DomainError if none."""
        return self._resolve(cls, to or self.home, exclude)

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

    def wanted_items(self) -> set[str]:
        """The items a queued or running goal is about."""
        return {e.goal.item for e in self._entries() if e.goal.item}

    def pending_goals(self) -> list[Goal]:
        """The queued goals and the running one."""
        return [e.goal for e in self._entries()]

    def _entries(self) -> list[RunningGoal]:
        return self.queue + ([self.current] if self.current else [])

    # -- the executive -----------------------------------------------------------------

    def run(self, until_idle: bool = True, max_steps: int = 500) -> list[GoalReport]:
        """Serve goals until the queue is empty (and, with ``until_idle``, no restock is due)."""
        finished: list[GoalReport] = []
        for _ in range(max_steps):
            if self.current is None:
                self._check_rules()
                if not self.queue and until_idle:
                    self.check_replenishment()
                if not self.queue:
                    break
                self.current = self._first_of(self.queue.pop(0))
                self.current.report.status = GoalStatus.RUNNING
                self.attempts.world_changed()  # what failed for another goal may not fail for this one
            done = self._step(self.current)
            if done:
                self._goal_done()
                for rule in self.rules:
                    rule.finished(self.current.report)
                finished.append(self.current.report)
                self.reports.append(self.current.report)
                self.current = None
            else:
                self._check_rules()  # between actions: a rule's goal may preempt this one
                self._maybe_preempt()
        return finished

    def _check_rules(self) -> None:
        for rule in self.rules:
            rule.check(self)

    def _first_of(self, entry: RunningGoal) -> RunningGoal:
        """``entry``, or the goal a rule serves before it (a recharge before a trip the battery
        cannot finish); ``entry`` then waits in the queue."""
        for rule in self.rules:
            first = rule.before_start(self, entry.goal)
            if first is not None:
                if not any(e.goal is first for e in self.queue):  # else a queued goal the rule promoted
                    self.post_goal(first)
                self.queue.append(entry)
                self.queue.sort(key=lambda e: (-e.goal.priority, e.goal.seq))
                chosen = next(e for e in self.queue if e.goal is first)
                self.queue.remove(chosen)
                return chosen
        return entry

    def _goal_done(self) -> None:
        """Forget what was told about releases and base targets for the finished goal."""
        self.reactor.goal_done()

    def _maybe_preempt(self) -> None:
        """Between actions: a strictly higher-priority goal takes over; the current one waits."""
        if self.queue and self.current and self.queue[0].goal.priority > self.current.goal.priority:
            self.current.report.preempted += 1
            self.current.remaining = None  # the world will have changed: replan on resume
            self.queue.append(self.current)
            self.queue.sort(key=lambda e: (-e.goal.priority, e.goal.seq))
            self.current = None

    def _step(self, entry: RunningGoal) -> bool:
        """Plan if needed, then execute one action. Returns True when the goal is finished."""
        report = entry.report
        if not entry.remaining:
            ran_through = entry.remaining == []  # the last plan's actions all succeeded
            plan = self._plan(entry)
            if plan is None:
                return True
            if not plan.actions:
                report.status = GoalStatus.ACHIEVED
                return True
            if ran_through and self._over_replan_limit(report, entry.slips):
                # a plan that runs through without reaching the goal (the world is not as
                # the plan expected) counts like a failure, or it would repeat forever
                report.reason = (f"gave up after {self.max_replans} replans; the plan ran through without "
                                 f"achieving the goal")
                return True
            entry.remaining = list(plan.actions)
        action = entry.remaining.pop(0)
        outcome = self._execute(action, report)
        if outcome.success:
            if self.mode == "online" or (self._kind(action) == FIND and self._goal_holds(entry.goal)):
                # a look changes beliefs, not the world: the item may have been where it is
                # wanted all along, and the rest of the plan would carry it there again
                entry.remaining = None
            return False
        report.failures.append(outcome)
        base = self._base_location()  # where the base stood, before the reaction moves the belief
        reaction = self._record_failure(outcome)
        entry.remaining = None
        if not reaction.replan:  # recovery.yaml: this failure ends the goal (like the replan limit)
            report.status = GoalStatus.FAILED
            report.reason = f"no recovery from {outcome.cause.name if outcome.cause else 'failure'} at {outcome.action}"
            return True
        exhausted = self._exhausted(outcome, base) or self._exhausted_move(outcome, base)
        if exhausted is not None and not self._skip_unmovable(entry, outcome, exhausted):
            role = self.recovery.role(outcome.action)
            reason = exhausted.describe(self.attempts.counts[exhausted], role.kind if role else "")
            return self._other_option(entry, reason + self._unmovable_note())
        if self._search_look(entry, outcome):
            return False
        self._chance_slip(entry, outcome)  # a slip's replan is free, up to a bound
        if self._over_replan_limit(report, entry.slips):
            report.reason = f"gave up after {self.max_replans} replans; last failure {outcome.action}: {outcome.cause}"
            return True
        return False

    def _goal_holds(self, goal: Goal) -> bool:
        """Whether every atom of the goal holds in the KB's state now."""
        state = self._state()
        atoms = parse_goal(goal.formula, self.planner.domain, state.objects)
        return all(atom in state.facts for atom in atoms)

    def _kind(self, action: Action) -> str | None:
        role = self.recovery.role(action)
        return role.kind if role else None

    def _state(self, report: GoalReport | None = None) -> SymbolicState:
        started = time.perf_counter()
        items = self.kb.individuals(cls="Item")
        unholdable = {item for item in items if self.grip_problem(item)} | self.attempts.unmovable
        state = symbolic_state(self.kb, self.robot, mobile=self.mobile, max_uncover=self.max_uncover,
                               unholdable=unholdable, reserved=self._reserved())
        if report is not None:
            report.timings["kb"] += time.perf_counter() - started
        return state

    def _reserved(self) -> dict[str, int]:
        """Place -> how many items the current goal still sets down there (``on`` atoms of its
        formula not yet believed): room that items set aside must leave free."""
        if self.current is None:
            return {}
        reserved: dict[str, int] = {}
        for atom in self._goal_atoms(self.current.goal):
            if atom[0] == "on" and len(atom) == 3 and not self.kb.ask("on_physical", atom[1], atom[2]):
                reserved[atom[2]] = reserved.get(atom[2], 0) + 1
        return reserved

    def _plan(self, entry: RunningGoal) -> Plan | None:
        """A plan for the goal from the KB state; on PlanNotFound apply the give-up rules.

        An item the gripper cannot hold is not tried: another instance, or give up now.
        """
        report = entry.report
        state = self._state(report)
        grip = self._grip_problem_of_goal(entry.goal, state)
        if grip is not None:
            return None if self._other_option(entry, grip) else self._plan(entry)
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

    def _execute(self, action: Action, report: GoalReport) -> Outcome:
        action = self.reactor.before(action)  # a blocked base target: its detour instead
        started = time.perf_counter()
        outcome = self.executor.execute(action)
        report.timings["execution"] += time.perf_counter() - started
        report.outcomes.append(outcome)
        if outcome.success:
            self.reactor.succeeded(action, self._wanted())
            role = self.recovery.role(action)
            if role is not None and role.kind not in (MOVE, FIND):
                # something was moved: failed attempts may succeed now (not one that blamed it)
                self.attempts.world_changed(moved=role.value(action, "item"))
        return outcome

    def _record_failure(self, outcome: Outcome) -> Reaction:
        """Write why an action failed into the KB so the next plan differs (DESIGN step 5).

        What is told for each action role and cause is the domain's recovery.yaml
        (``planners.reactions.table``), carried out by ``planners.reactions.reactor.Reactor``.
        """
        return self.reactor.failed(outcome, self._wanted())

    def _wanted(self) -> str | None:
        return self.current.goal.item if self.current else None
