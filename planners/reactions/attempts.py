"""What a goal has tried and seen fail, so the Task Manager never replans into it unchanged.

An attempt is the failed action with its arguments, the cause, the objects the cause
names and where the base stood. The same attempt failing ``limit`` times (default 2: the
first failure is retried once, after the reaction of ``recovery.yaml`` re-perceived or
re-approached) while nothing in the world moved means the option is exhausted: the
Task Manager then takes another one (another instance of an ordered class) or gives up
with the cause at once, instead of replanning the same action until the replan limit.
Anything moved by the robot (a pick, release or relocation that succeeded) changes the
conditions, and every option is open again. Base moves count like every other action (a
move the planner repeats from the same spot ends too); a base move or a look that succeeds
moves nothing, so it opens nothing again.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from planners.actions import Cause, Outcome

#: Causes a retry under unchanged conditions may cure: a slip is chance, the next grasp may hold.
BY_CHANCE = frozenset({Cause.GRASP_LOST})
#: What would have to change for the same attempt to end otherwise (named in the reason).
NEEDS = {
    Cause.BLOCKED_BY: "the blocking objects moved out of the way",
    Cause.OUT_OF_REACH: "a base pose from which the arm reaches",
    Cause.NO_GRASP: "a grasp that fits the item",
    Cause.NOT_FOUND: "another place or viewpoint",
    Cause.RELEASE_FAILED: "another release slot",
    Cause.MOTION_FAILED: "another base pose or a changed scene",
    Cause.BASE_BLOCKED: "a free way for the base",
}


#: (action kind, cause) of an exhausted attempt naming no blocker, and how the give-up names
#: it: out of reach only where the TMI's reach checks said so (OUT_OF_REACH: no IK solution,
#: or only ones that hit fixed things, for every try); a pick whose motions failed otherwise
#: (a planner that found no path, a hand line that could not be followed) is named for that
UNREACHABLE = {("pick", Cause.OUT_OF_REACH): "out of the arm's reach (OUT_OF_REACH)",
               ("pick", Cause.MOTION_FAILED): "no arm motion found, nothing movable in the way (MOTION_FAILED)"}


@dataclass(frozen=True)
class Attempt:
    """One failed try: action (with its arguments), cause, the objects named, base location."""

    action: str
    cause: Cause | None
    objects: tuple[str, ...]
    base: str
    why: str = field(default="", compare=False)  # the last failure's message (which check said so)

    @classmethod
    def of(cls, outcome: Outcome, base: str) -> "Attempt":
        return cls(str(outcome.action), outcome.cause, tuple(sorted(outcome.objects)), base, outcome.message or "")

    def describe(self, times: int, kind: str = "") -> str:
        """Why the option is exhausted; ``kind`` (the action's role) lets an unblocked pick
        be called what its checks found (``UNREACHABLE``), with the TMI's last message: the
        reach check that found it unreachable, or the stages its motions failed at."""
        cause = self.cause.name if self.cause else "failure"
        needs = NEEDS.get(self.cause, "a changed world")
        blame = f" by {', '.join(self.objects)}" if self.objects else ""
        text = (f"{self.action} failed {times} times with {cause}{blame} from {self.base} under unchanged "
                f"conditions; a retry needs {needs}")
        label = UNREACHABLE.get((kind, self.cause))
        if label and not self.objects:
            return f"{label}: {text}" + (f" ({self.why})" if self.why else "")
        return text


@dataclass
class AttemptLog:
    """Counts each failed attempt since the world last changed."""

    limit: int = 2
    counts: Counter = field(default_factory=Counter)
    #: items an exhausted attempt could not move out of the way (the told ``unmovable`` fact
    #: may be retracted sooner, when the base moves on to the next hider; under unchanged
    #: conditions the robot does not go back to one of these)
    unmovable: set[str] = field(default_factory=set)

    #: attempts kept through a move of the very objects they blamed (``world_changed(moved=)``):
    #: one more failure is allowed for them (the next set-aside goes farther)
    kept: set = field(default_factory=set)
    #: attempts whose blamed item later failures moved (``failure_moved``): one more try per
    #: knock (a slip is chance; the replan limit bounds the slips)
    knocked: Counter = field(default_factory=Counter)

    def failed(self, outcome: Outcome, base: str, *, limit: int | None = None) -> Attempt | None:
        """Record a failure; the attempt when it is exhausted (retrying it cannot differ).

        ``limit``: this attempt's own count instead of the log's (a failure with a recovery
        of its own that takes more tries, such as a blocked base target's detour)."""
        if outcome.cause in BY_CHANCE:
            return None
        attempt = Attempt.of(outcome, base)
        self.counts[attempt] += 1
        allowed = (self.limit if limit is None else limit) + (attempt in self.kept) + self.knocked[attempt]
        return attempt if self.counts[attempt] >= allowed else None

    def world_changed(self, moved: str | None = None) -> None:
        """Something was moved: every attempt may end otherwise now, except one that blamed
        the ``moved`` item itself (BLOCKED_BY it): the same blame after that item was set
        aside means the move did not clear the way, and a relocation repeated until the
        replan limit (seen: a sponge set aside seven times beside the bowl it blocked)."""
        keep = {a: n for a, n in self.counts.items() if moved is not None and a.cause is Cause.BLOCKED_BY
                and moved in a.objects}
        self.counts = Counter(keep)
        self.kept = set(keep)
        self.knocked = Counter({a: n for a, n in self.knocked.items() if a in self.kept})
        self.unmovable.clear()

    def failure_moved(self, item: str) -> None:
        """A failure moved ``item`` (its pick slipped and knocked it, it was let go on the
        way): the facts told about it are retracted, so a plan may try what it blocked
        again, and that may be blocked by it again. The attempts that blamed it get one more
        try per knock, on top of those a set-aside of it gives; no other count changes
        (nothing else moved). Per knock, not once: a slip is chance (``BY_CHANCE``), and a
        blocker that slipped twice ended the pick it blocked although the third pick of the
        blocker could hold (fulfillment seed 1207: cereal_box_1 in front of cookie_box_2).
        Each knock is a failure the replan limit counts, so the tries stay bounded."""
        self.knocked.update(a for a in self.counts if a.cause is Cause.BLOCKED_BY and item in a.objects)
