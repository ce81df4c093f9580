"""Query budgets and ``ask_raw``: the notebook surface of the KB, bounded and sandboxed.

Every query runs under two limits (``kp_bounded/2`` in ``rules/raw_query.pl``):

* an inference budget (``call_with_inference_limit/3``): it counts work, so a query
  that exceeds it does so on every machine;
* a wall-clock limit (``call_with_time_limit/2``), only a safety net for work that
  inferences do not count (a huge ``msort``, big-integer arithmetic).

Both release the process-wide Prolog lock when they fire, and raise ``QueryError``.

``ask_raw`` texts are checked by SWI-Prolog's ``library(sandbox)``, extended only with
the KB's own predicates; see ``rules/raw_query.pl``.
"""

from __future__ import annotations

import math
from typing import Any, Callable

from core.errors import QueryError, shown
from kb.prolog import Compound, PrologEngine, utf8

#: Inference budget of one query. The heaviest query of the test and engine suites
#: (the spatial rules over a shipped scene) stays far below it; a runaway query hits
#: it in about a second.
QUERY_INFERENCE_LIMIT = 10_000_000
#: Wall-clock safety net of one query, in seconds.
QUERY_TIME_LIMIT_S = 10.0
#: Longest ``ask_raw`` text, in characters (a notebook goal is a line or two).
RAW_QUERY_MAX_CHARS = 10_000


def check_limits(inference_limit: Any, time_limit_s: Any, what: str) -> tuple[int, float]:
    """Validate a pair of query limits (None = the default constant)."""
    if inference_limit is None:
        inference_limit = QUERY_INFERENCE_LIMIT
    if isinstance(inference_limit, bool) or not isinstance(inference_limit, int) or inference_limit <= 0:
        raise QueryError(f"{what}: inference_limit must be a positive int, got {shown(inference_limit)}")
    if time_limit_s is None:
        time_limit_s = QUERY_TIME_LIMIT_S
    if isinstance(time_limit_s, bool) or not isinstance(time_limit_s, (int, float)) \
            or not math.isfinite(time_limit_s) or time_limit_s <= 0:
        raise QueryError(f"{what}: time_limit_s must be a positive finite number of seconds, got {shown(time_limit_s)}")
    return inference_limit, float(time_limit_s)


class RawQueries:
    """A part of ``KnowledgeBase``: the budget of every query and ``ask_raw``.

    Parameters
    ----------
    engine, module:
        The shared Prolog engine and the KB's module in it.
    limits:
        The KB's default ``(inferences, seconds)`` per query (from ``check_limits``).
    known_predicates:
        The KB's ``known_predicates()``: what a raw goal may call besides safe builtins.
    """

    def __init__(self, engine: PrologEngine, module: str, limits: tuple[int, float],
                 known_predicates: Callable[[], dict[str, int]]):
        self.engine = engine
        self.module = module
        self.limits = limits
        self.known_predicates = known_predicates

    def query_limits(self, inference_limit: int | None, time_limit_s: float | None, what: str) -> Compound:
        """``limits(Inferences, Seconds)`` for one call: the given ones, else the KB's defaults."""
        default_inferences, default_seconds = self.limits
        limits = check_limits(default_inferences if inference_limit is None else inference_limit,
                              default_seconds if time_limit_s is None else time_limit_s, what)
        return Compound("limits", limits)

    def ask_raw(self, goal: str, *, inference_limit: int | None = None,
                time_limit_s: float | None = None) -> list[dict[str, Any]]:
        """Solve a Prolog goal given as text (for notebooks), e.g.
        ``"on_physical(X, display_1), instance_of(X, 'CoffeeCan')"``.

        Only the KB predicates and side-effect-free builtins (comparison, arithmetic, member,
        findall, between, msort, ...) may be called: the goal must pass ``library(sandbox)``, and
        it can never change the world model (use ``tell``/``retract``). One goal only: text after
        the first full stop is refused.

        Raises
        ------
        QueryError
            Not a text, longer than ``RAW_QUERY_MAX_CHARS``, a syntax error, an unsafe or unknown
            predicate, or the query exceeded ``inference_limit`` / ``time_limit_s``.
        """
        if not isinstance(goal, str) or not goal.strip():
            raise QueryError(f"ask_raw: expected a Prolog goal as text, got {shown(goal)}")
        if len(goal) > RAW_QUERY_MAX_CHARS:
            raise QueryError(f"ask_raw: the goal text has {len(goal)} characters; at most "
                             f"{RAW_QUERY_MAX_CHARS} (RAW_QUERY_MAX_CHARS) are accepted")
        utf8(goal, "ask_raw: goal text")
        limits = self.query_limits(inference_limit, time_limit_s, "ask_raw")
        known = [Compound("/", (name, arity)) for name, arity in sorted(self.known_predicates().items())]
        return self.engine.ask_text(self.module, goal, known, limits)
