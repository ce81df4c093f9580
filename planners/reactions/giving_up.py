"""How a goal ends when its options run out: another instance, or giving up with the cause.

A mixin of ``planners.manager.TaskManager`` (it reads the manager's KB, planner, recovery
table and attempt log). An attempt that failed twice under unchanged conditions
(``planners.reactions.attempts``) or an item the gripper cannot hold ends the current option: an
order of a class takes another instance; any other goal is given up at once and the robot
goes home empty-handed. An exhausted attempt on an item the goal does not name (moved only
because it is in the way of the goal's item or may hide it) ends only that item's option: it
is told ``unmovable`` and the search goes on (other hiders, other places, another approach).
No plan at all (``PlanNotFound``) gives up with where the item was looked for and what could
not be moved. The budgets that end a goal live here too: the replan limit, the looks of a
search and the slips from the hand that are not replans, base moves in the attempt log.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from core.errors import DomainError, PlanNotFound
from planners.actions import Cause, Outcome
from planners.reactions.attempts import BY_CHANCE, Attempt
from planners.goals import Goal, GoalReport, GoalStatus
from planners.reactions.reactor import BASE_BLOCKED_TRIES
from planners.reactions.table import FIND, MOVE
from planners.state import BASE_BLOCKED, BASE_NEAR, MOVED_FOR, UNMOVABLE, told_answers
from planners.task import SymbolicState, parse_goal

if TYPE_CHECKING:
    from planners.manager import RunningGoal


class GivingUp:
    """The ways a goal's options end (mixed into ``TaskManager``)."""

    def _exhausted(self, outcome: Outcome, base: str) -> Attempt | None:
        """The failed attempt when it failed as often as the log allows under unchanged
        conditions (base motions have their own detours in recovery.yaml)."""
        role = self.recovery.role(outcome.action)
        if role is not None and role.kind == MOVE:
            return None
        exhausted = self.attempts.failed(outcome, base)
        item = role.value(outcome.action, "item") if role is not None else None
        if exhausted is None and item and self.recovery.lifecycle.moves(role.kind, outcome):
            self.attempts.failure_moved(item)  # its facts were retracted: what it blocked is tried again
        return exhausted

    def _skip_unmovable(self, entry: RunningGoal, outcome: Outcome, attempt: Attempt) -> bool:
        """An exhausted attempt on an item the goal does not name: that item is in the way or
        may hide the goal's item, and other ways to look or reach remain; it is told
        ``unmovable`` (the next plans skip it) and the goal goes on (True)."""
        role = self.recovery.role(outcome.action)
        item = role.value(outcome.action, "item") if role is not None and role.kind != MOVE else None
        if item is None or item in self._goal_items(entry.goal):
            return False
        self.reactor.unmovable(item, self.robot)
        self.attempts.unmovable.add(item)
        cause = attempt.cause.name if attempt.cause else "failure"
        self.unmovable_why[item] = f"{attempt.action} failed {self.attempts.counts[attempt]} times with {cause}"
        return True

    def _goal_atoms(self, goal: Goal) -> list[tuple[str, ...]]:
        """The goal formula's atoms over the KB's individuals (none for a formula that no
        longer parses: an item the KB forgot)."""
        objects = {name: "item" for name in self.kb.individuals(cls="Item")}
        objects.update({name: "place" for name in self.kb.individuals(cls="Furniture")})
        objects[self.robot] = "robot"
        try:
            return parse_goal(goal.formula, self.planner.domain, objects)
        except DomainError:
            return []

    def _goal_items(self, goal: Goal) -> set[str]:
        """Every item the goal names (its formula, the ordered item)."""
        items = set(self.kb.individuals(cls="Item"))
        named = {name for atom in self._goal_atoms(goal) for name in atom[1:] if name in items}
        return named | ({goal.item} if goal.item else set())

    def _unmovable_note(self) -> str:
        """What a give-up reason adds about the items the robot could not move out of the way."""
        items = sorted({a["X"] for a in told_answers(self.kb, UNMOVABLE, "X", self.robot)} | self.attempts.unmovable)
        if not items:
            return ""
        why = "; ".join(f"{item}: {self.unmovable_why[item]}" if item in self.unmovable_why else item for item in items)
        return f" (could not be moved out of the way: {why})"

    def _base_location(self) -> str:
        near = [a["I"] for a in told_answers(self.kb, BASE_NEAR, self.robot, "I")]
        at = near or sorted(a["F"] for a in self.kb.ask("robot_at", self.robot, "F"))
        return ", ".join(at) or "the aisle"

    def _other_option(self, entry: RunningGoal, reason: str) -> bool:
        """The goal's way is exhausted: an order of a class takes another instance (False: go on),
        else the goal is given up at once with ``reason`` and the robot goes home (True)."""
        goal, report = entry.goal, entry.report
        if goal.cls and goal.item and goal.to:
            goal.dropped.append(goal.item)
            try:
                item = self._resolve(goal.cls, goal.to, exclude=set(goal.dropped))
            except DomainError:
                item = None
            if item is not None:
                report.reason = f"{goal.item}: {reason}; ordered {item} instead"
                goal.item, goal.formula = item, f"(on {item} {goal.to})"
                entry.remaining = None
                self.attempts.world_changed()
                return False
        report.reason, report.status = reason, GoalStatus.GAVE_UP
        self._return_home(report)
        return True

    def _grip_problem_of_goal(self, goal: Goal, state: SymbolicState) -> str | None:
        """Why an item the goal must move cannot be held at all (known before the first try)."""
        for name in self._unheld_goal_items(goal, state, pending_only=True):
            problem = self.grip_problem(name)
            if problem:
                return f"{problem} ({Cause.NO_GRASP.name}: no grasp fits, not tried)"
        return None

    def _unheld_goal_items(self, goal: Goal, state: SymbolicState, *, pending_only: bool = False) -> list[str]:
        """Items the goal formula names that are not in the hand (in atoms not yet true, with
        ``pending_only``)."""
        try:
            atoms = parse_goal(goal.formula, self.planner.domain, state.objects)
        except DomainError:
            return []
        # an atom's first argument is what it moves: (on_item can box) moves the can, not the box
        return [name for atom in atoms if not (pending_only and atom in state.facts) for name in atom[1:2]
                if state.objects.get(name) == "item" and not state.holds("holding", name)]

    def _give_up(self, entry: RunningGoal, state: SymbolicState, error: PlanNotFound) -> None:
        """No plan: the item is nowhere left to look -> back home, empty-handed, say why."""
        report, item = entry.report, entry.goal.item or self._sought_item(entry.goal, state)
        searched = sorted(a["F"] for a in self.kb.ask("not_found", item, "F")) if item else []
        if item and searched:
            report.reason = f"{item} not found at {', '.join(searched)}"
            moved = sorted(a["X"] for a in self.kb.ask(MOVED_FOR, "X", item))
            if moved:
                report.reason += f" (also looked behind {', '.join(moved)})"
            report.reason += self._unmovable_note()
        else:
            report.reason = f"no plan for {entry.goal.formula}: {error.status}" + (f" ({error.why})" if error.why else "")
            blocked = sorted(a["T"] for a in self.kb.ask(BASE_BLOCKED, self.robot, "T"))
            if blocked:
                why = [f"{t}: {self.reactor.base_why[t]}" for t in blocked if t in self.reactor.base_why]
                report.reason += f" (the base cannot reach {', '.join(blocked)}" + (f"; {'; '.join(why)}" if why else "") + ")"
            report.reason += self._unmovable_note() + "".join(
                self._mutual_note(name) for name in self._unheld_goal_items(entry.goal, state))
        report.status = GoalStatus.GAVE_UP if searched else GoalStatus.FAILED
        self._return_home(report)
        return None

    def _mutual_note(self, item: str) -> str:
        """What a give-up reason adds when ``item`` and an item in its way block each other
        (``occludes`` both ways, told or computed): each must be moved before the other, so
        no plan exists (fulfillment seed 1411: cereal_box_1, knocked back by a slip, blamed
        on cereal_box_2 behind it, which it stands in front of)."""
        before = {a["O"] for a in self.kb.ask("occludes", "O", item)}
        mutual = sorted(o for o in before if o != item and self.kb.ask("occludes", item, o))
        return f" ({item} and {', '.join(mutual)} are each in the other's way)" if mutual else ""

    def _sought_item(self, goal: Goal, state: SymbolicState) -> str | None:
        """The first item a goal formula names that is neither held nor located (searched for)."""
        located = {f[1] for f in state.facts if f[0] == "on"}
        return next((name for name in self._unheld_goal_items(goal, state) if name not in located), None)

    def _return_home(self, report: GoalReport) -> None:
        """Plan and run `(robot_at robot home) (hand_empty robot)`; failures are only recorded.

        The way home never repeats an action that already failed (base moves aside): in
        the goal since the world last changed (the attempt log), or on this way home. The
        planner would choose the same release again from the same state (a fixed-base arm
        repeated one failing release up to the replan limit); the robot stops where it is
        instead, and the reason says which action it would have repeated."""
        formula = f"(and (robot_at {self.robot} {self.home}) (hand_empty {self.robot}))"
        failed = {attempt.action for attempt in self.attempts.counts}
        for _ in range(self.max_replans + 1):
            try:
                plan = self.planner.plan(self._state(report), formula)
            except PlanNotFound:
                report.reason += "; could not return home"
                return
            if not plan.actions:
                return
            for action in plan.actions:
                if str(action) in failed and not self._is_move(action):
                    report.reason += f"; could not return home: {action} failed already"
                    return
                outcome = self._execute(action, report)
                if not outcome.success:
                    report.failures.append(outcome)
                    self._record_failure(outcome)
                    failed.add(str(action))
                    break

    def _is_move(self, action) -> bool:
        """A base move may end otherwise the next time (a slip, a detour): it may be repeated."""
        role = self.recovery.role(action)
        return role is not None and role.kind == MOVE

    def _search_look(self, entry: RunningGoal, outcome: Outcome) -> bool:
        """Whether a failure is a step of the search, not counted as a replan: a look that did
        not see the item (NOT_FOUND) rules a place out, and the search is bounded by itself
        (every place once, again only behind a removed hider: ``max_uncover``). Counting those
        looks let a wrong belief spend the replan budget before the item's true place was
        looked at (moving hiders at the believed place failed, each one a replan). The looks
        not counted are bounded too: the places and the removals, twice over."""
        if self._kind(outcome.action) != FIND or outcome.cause is not Cause.NOT_FOUND:
            return False
        if entry.looks >= 2 * (len(self.kb.individuals(cls="Furniture")) + self.max_uncover):
            return False
        entry.looks += 1
        return True

    def _chance_slip(self, entry: RunningGoal, outcome: Outcome) -> bool:
        """Whether a failure is chance, its replan not counted against the limit (counted in
        ``entry.slips``): an item lost from the hand (``BY_CHANCE``: GRASP_LOST) says nothing
        about the plan, and the next grasp may hold.
        Counting the slips let them spend the replan budget that the failures which do ask
        for another plan need (fulfillment seed 1130: three slips, of two blockers and the
        ordered can, left no replan for a release that missed its slot). Bounded by itself:
        at most half the replan limit such slips per goal; the later ones count as replans."""
        if outcome.cause not in BY_CHANCE or entry.slips >= self.max_replans // 2:
            return False
        entry.slips += 1
        return True

    def _exhausted_move(self, outcome: Outcome, base: str) -> Attempt | None:
        """Base moves count in the attempt log too: the same failing MoveBase replanned from
        the same spot stops like any other attempt. BASE_BLOCKED first runs the reactor's own
        escalation (a retry, then the detour), so it counts once past those tries."""
        if self._kind(outcome.action) != MOVE:
            return None
        allowed = BASE_BLOCKED_TRIES + 1 if outcome.cause is Cause.BASE_BLOCKED else None
        return self.attempts.failed(outcome, base, limit=allowed)

    def _over_replan_limit(self, report: GoalReport, free: int = 0) -> bool:
        """Count one replan; past the limit (not counting ``free`` ones: the goal's chance
        slips) the goal has FAILED (the caller says why)."""
        report.replans += 1
        if report.replans - free > self.max_replans:
            report.status = GoalStatus.FAILED
            return True
        return False
