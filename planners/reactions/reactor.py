"""The steps of ``recovery.yaml`` carried out on the KB: failure causes become told facts.

``Reactor`` keeps what the steps remember during one goal (how often each base target
was blocked, the detours taken instead) and applies the reaction ``RecoveryTable`` gives
for an action's success or failure. Each step ``x`` of ``planners.reactions.table.STEPS`` is
the method ``_x``; it reads the action's arguments by role (item, place, robot, ...).
Told facts about releases and base targets last for the goal only (``goal_done``); every
told fact the table's ``lifecycle`` names also ends when an item it is about was moved or
seen elsewhere (``planners.reactions.lifecycle.Ledger``): before an action's reaction tells
what its outcome showed, what the action moved and what it saw retract the older facts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from planners.actions import Action, Outcome
from planners.reactions.lifecycle import Ledger
from planners.reactions.table import MOVE, SUCCESS, ActionRole, Reaction, RecoveryTable
from planners.state import BASE_BLOCKED, BASE_NEAR, MOVED_FOR, NO_RELEASE, UNMOVABLE, start_target

BASE_BLOCKED_TRIES = 2  # BASE_BLOCKED on one base target this often: approach it another way
TOLD = (BASE_NEAR, MOVED_FOR, NO_RELEASE, BASE_BLOCKED, UNMOVABLE, "not_found", "unreachable_from", "occludes")


@dataclass
class _Context:
    """One action with its role and outcome, as the steps see it."""

    action: Action
    role: ActionRole
    outcome: Outcome | None
    wanted: str | None  # the current goal's item

    def __getattr__(self, name: str) -> str | None:  # ctx.item, ctx.place, ctx.robot, ...
        if name in ("robot", "item", "place", "target", "beneficiary", "onto"):
            return self.role.value(self.action, name)
        raise AttributeError(name)


class Reactor:
    """Applies a domain's recovery table to the KB; see ``planners.manager.TaskManager``."""

    def __init__(self, kb: Any, table: RecoveryTable):
        self.kb, self.table = kb, table
        self._base_failures: dict[str, int] = {}  # base target -> BASE_BLOCKED count (this goal)
        self._detour: dict[str, str] = {}  # blocked base target -> the target stood at instead
        self._detoured: str | None = None  # the symbolic target of the last detoured move
        self.base_why: dict[str, str] = {}  # base target -> the last BASE_BLOCKED message (this goal)
        self.ledger = Ledger(kb, table.lifecycle)  # what retracts the facts told here
        for name in TOLD:  # declared already, or computed (occludes): declare_told does nothing
            self.kb.declare_told(name, 2)
        for name, life in table.lifecycle.facts.items():  # a fact of the domain's own
            self.kb.declare_told(name, len(life.args))

    def before(self, action: Action) -> Action:
        """The action to execute: a move to a blocked base target goes to its detour instead."""
        role = self.table.role(action)
        if role is None or role.kind != MOVE:
            return action
        target = role.value(action, "target")
        self._detoured = target if target in self._detour else None
        return role.with_value(action, "target", self._detour[target]) if self._detoured else action

    def succeeded(self, action: Action, wanted: str | None = None) -> None:
        self._run(action, None, wanted, self.table.reaction(action, SUCCESS))

    def failed(self, outcome: Outcome, wanted: str | None = None) -> Reaction:
        """Tell the KB why ``outcome.action`` failed (DESIGN step 5); returns the reaction."""
        reaction = self.table.reaction(outcome.action, outcome.cause)
        self._run(outcome.action, outcome, wanted, reaction)
        return reaction

    def goal_done(self) -> None:
        """Forget what was told about releases and base targets for the finished goal."""
        for name in (NO_RELEASE, BASE_BLOCKED):  # declared in __init__; nothing told is no error
            self.ledger.retract(name, "A", "B")
        self._base_failures.clear()
        self.base_why.clear()
        self._detour.clear()
        self._detoured = None

    def _run(self, action: Action, outcome: Outcome | None, wanted: str | None, reaction: Reaction) -> None:
        role = self.table.role(action)
        # what the action moved and saw ends the older facts before its own are told
        if role is not None and role.value(action, "item") and self.table.lifecycle.moves(role.kind, outcome):
            self.ledger.moved(role.value(action, "item"))
        self.ledger.sweep()
        if role is None:
            return
        ctx = _Context(action, role, outcome, wanted)
        held = outcome is not None and ctx.item is not None and self._holds(ctx.item)
        for step in reaction.steps(held):
            getattr(self, f"_{step}")(ctx)

    def unmovable(self, item: str, robot: str) -> None:
        """``robot`` could not move ``item`` out of the way (its tries are exhausted): the next
        plans skip it; the table's lifecycle says what retracts it (the item seen elsewhere,
        the base standing elsewhere)."""
        self._tell(UNMOVABLE, item, robot)

    def _tell(self, name: str, *args: str) -> None:
        self.kb.tell(name, *args)
        self.ledger.told(name, args)

    # -- the steps ---------------------------------------------------------------------

    def _not_found(self, ctx: _Context) -> None:
        self._tell("not_found", ctx.item, ctx.place)

    def _occludes(self, ctx: _Context) -> None:
        for blocker in ctx.outcome.objects if ctx.outcome else ():
            if blocker != ctx.item:
                self._tell("occludes", blocker, ctx.item)

    def _unreachable_from(self, ctx: _Context) -> None:
        self._tell("unreachable_from", ctx.item, ctx.place)

    def _forget_pose(self, ctx: _Context) -> None:
        if not self._holds(ctx.item):
            self.kb.forget_pose(ctx.item)

    def _heaped_over(self, ctx: _Context) -> None:
        """Let go over a basket and seen resting on what lies in it, above the rim: told, so
        that the basket stays full (``free_capacity``) when the item's pose is forgotten
        next (to be looked for again); the lifecycle ends it when the item is seen or moved."""
        for answer in self.kb.ask("heaped_over", ctx.item, "B"):
            self._tell("heaped_over", ctx.item, answer["B"])

    def _forget_onto(self, ctx: _Context) -> None:
        """The item put on another was not seen where it was let go: where the other one is
        is in doubt too (it may have been moved, or seen wrong); look at both again."""
        self.kb.forget_pose(ctx.onto)

    def _forget_base_near(self, ctx: _Context) -> None:
        for answer in self.kb.ask(BASE_NEAR, ctx.robot, "I"):
            self.kb.retract(BASE_NEAR, ctx.robot, answer["I"])

    def _no_release(self, ctx: _Context) -> None:
        """Still in the hand: not from here onto there; the next plan sets it down elsewhere."""
        self._tell(NO_RELEASE, self.base_target(ctx.robot), ctx.place)

    def _moved_for_hidden(self, ctx: _Context) -> None:
        """A pick that cannot work of an item moved to look behind it counts as tried: for the
        items it may hide, and for those not found where it was picked (after a slip the KB may
        no longer see it where it hid them: it counts all the same)."""
        hidden = {a["T"] for a in self.kb.ask("may_hide", ctx.item, "T")}
        if ctx.place:
            hidden |= {a["T"] for a in self.kb.ask("not_found", "T", ctx.place)}
        self._tried(ctx.item, sorted(hidden))

    def _moved_for_beneficiary(self, ctx: _Context) -> None:
        """A failed move aside for a not-found item counts as tried: the next plan tries another."""
        self._tried(ctx.item, [ctx.beneficiary])

    def _tried(self, item: str, hidden: list[str]) -> None:
        for target in hidden:
            if target != item and not self.kb.ask("located", target) and self.kb.ask("not_found", target, "F"):
                self._tell(MOVED_FOR, item, target)

    def _base_blocked(self, ctx: _Context) -> None:
        """BASE_BLOCKED on the target driven to: once more unchanged (base slip), then from the
        other target of the pair item / furniture front, then never again."""
        robot, target = ctx.robot, ctx.target
        self._base_failures[target] = self._base_failures.get(target, 0) + 1
        if ctx.outcome is not None and ctx.outcome.message:
            self.base_why[target] = ctx.outcome.message  # the give-up reason says why
        if self._base_failures[target] < BASE_BLOCKED_TRIES:
            return
        detoured = [t for t, alt in self._detour.items() if alt == target]
        if detoured:  # the detour is blocked too
            for symbolic in detoured:
                self._tell(BASE_BLOCKED, robot, symbolic)
                self._detour.pop(symbolic)
            self._tell(BASE_BLOCKED, robot, target)
            return
        alternative = self._alternative_target(target, ctx.wanted)
        if alternative and self._base_failures.get(alternative, 0) < BASE_BLOCKED_TRIES:
            self._detour[target] = alternative
        else:
            self._tell(BASE_BLOCKED, robot, target)

    def _detour_unreachable(self, ctx: _Context) -> None:
        if self._detoured:  # the detour does not reach either
            self._tell(BASE_BLOCKED, ctx.robot, self._detoured)
            self._detour.pop(self._detoured, None)

    def _base_near(self, ctx: _Context) -> None:
        """Keep the told base_near(robot, item) fact in step with the base."""
        self._forget_base_near(ctx)
        if ctx.target in set(self.kb.individuals(cls="Item")):
            self.kb.tell(BASE_NEAR, ctx.robot, ctx.target)

    def _released(self, ctx: _Context) -> None:
        """A released item stands where the geometry says: told occlusions by it are stale,
        and so are the failed releases of the hand (they were about the held item)."""
        for name, args in (("occludes", (ctx.item, "T")), (NO_RELEASE, ("T", "F"))):
            self.ledger.retract(name, *args)  # nothing told (the occlusion was computed) is no error

    def _uncovered(self, ctx: _Context) -> None:
        """The item was moved aside while the beneficiary is not found at the place: it may be
        visible now, so not_found is stale (look again); each item is moved once per beneficiary."""
        hidden, place = ctx.beneficiary, ctx.place
        if self.kb.ask("located", hidden) or not self.kb.ask("not_found", hidden, place):
            return
        self._tell(MOVED_FOR, ctx.item, hidden)
        self.ledger.retract("not_found", hidden, place)

    # -- KB views ----------------------------------------------------------------------

    def base_target(self, robot: str) -> str:
        """The symbolic base target the robot stands at: close to an item, or a furniture front."""
        near = [a["I"] for a in self.kb.ask(BASE_NEAR, robot, "I")]
        if near:
            return near[0]
        at = sorted(a["F"] for a in self.kb.ask("robot_at", robot, "F"))
        return at[0] if at else start_target(robot)

    def _alternative_target(self, target: str, wanted: str | None) -> str | None:
        """An item's furniture front, or a furniture's located item (the goal's item first)."""
        places = set(self.kb.individuals(cls="Furniture"))
        located = {a["I"] for a in self.kb.ask("located", "I")}
        if target not in places:
            on = sorted(a["F"] for a in self.kb.ask("on_physical", target, "F") if a["F"] in places)
            return on[0] if on else None
        items = sorted((a["I"] for a in self.kb.ask("on_physical", "I", target) if a["I"] in located),
                       key=lambda i: (i != wanted, i))
        return items[0] if items else None

    def _holds(self, item: str) -> bool:
        return bool(self.kb.ask("grasped_by", item, "H"))
