"""Work budgets for OMPL queries: a query ends after a number of validity checks, not seconds.

A seeded query that stops on a count of validity checks draws the same samples and
returns the same path however busy the machine is; one that stops on seconds does not.
The wall clock remains only as a safety net (``safety_time_s``), far above normal use.

>>> checks = []
>>> budget = CheckBudget(lambda: len(checks), max_checks=2, safety_time_s=30.0)
>>> [budget.check(lambda: checks.append(1) is None) for _ in range(3)], budget.used
([True, True, False], 2)
>>> budget.condition().eval(), budget.failure().name
(True, 'BUDGET_EXHAUSTED')
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from typing import Callable, Iterator

import ompl.base as ob

from core.errors import DomainError

from motion.params import DEFAULT
from motion.results import MotionStatus

#: the defaults of ``MotionParams.max_checks_per_query`` and ``safety_time_s_per_query``
#: (how they were measured is said there), kept under the names other packages import
DEFAULT_MAX_CHECKS = DEFAULT.max_checks_per_query
DEFAULT_SAFETY_TIME_S = DEFAULT.safety_time_s_per_query


def validated(max_checks: int, safety_time_s: float) -> tuple[int, float]:
    """(max_checks, safety_time_s) checked: a whole number of checks >= 1 and seconds > 0."""
    if isinstance(max_checks, bool) or int(max_checks) != max_checks or max_checks < 1:
        raise DomainError(f"max_checks: expected a whole number of validity checks >= 1, got {max_checks!r}")
    if not safety_time_s > 0:
        raise DomainError(f"safety_time_s: expected seconds > 0, got {safety_time_s!r}")
    return int(max_checks), float(safety_time_s)


class CheckBudget:
    """The validity checks one query may spend, counted by a running counter.

    ``count`` returns the checker's running total (``CollisionChecker.checks``); the
    budget counts from its value at construction, so everything the query checks counts.
    Every validity check of the query goes through ``check``: the check that spends the
    budget also fires OMPL's termination condition (``condition``), and with ``refuse``
    any check a planner still makes before it next tests the condition is refused
    (reported invalid, not run), so a query never runs more than ``max_checks`` checks
    and the count it reports is exact.

    Why the checker fires the condition instead of OMPL polling a Python callable
    (``ob.PlannerTerminationCondition(fn)``): ``solve`` in the ompl 2.0.1 bindings keeps
    the GIL, and PRM/PRMstar evaluate the condition in a second thread, which then waits
    for the GIL while the main thread waits to join it (a deadlock, seen with gdb). The
    condition here is OMPL's own timed one (the safety net), which no thread needs Python
    to evaluate; ``terminate()`` on it may be called while other threads evaluate it.
    """

    def __init__(self, count: Callable[[], int], *, max_checks: int, safety_time_s: float, refuse: bool = True):
        self.max_checks, self.safety_time_s = validated(max_checks, safety_time_s)
        self.refuse = refuse
        self._count = count
        self._first = count()
        self._began = time.perf_counter()
        self._condition = ob.timedPlannerTerminationCondition(self.safety_time_s)
        self.active = True  # False: checks pass through uncounted against the budget (after the solve)
        self._delegate: CheckBudget | None = None  # judges the checks instead, in ``separately``

    @property
    def used(self) -> int:
        """Checks run since the query began."""
        return self._count() - self._first

    def left(self) -> int:
        """Checks still allowed (0 when spent)."""
        return max(0, self.max_checks - self.used)

    def spent(self) -> bool:
        return self.used >= self.max_checks

    def check(self, valid: Callable[[], bool]) -> bool:
        """``valid()``, unless the budget is spent (then False when ``refuse``); fires the
        termination condition once the budget is spent."""
        if self._delegate is not None:
            return self._delegate.check(valid)
        if not self.active:
            return valid()
        if self.spent():
            self._condition.terminate()
            if self.refuse:
                return False
        result = valid()
        if self.spent():
            self._condition.terminate()
        return result

    def runs_at_most(self, wanted: int) -> int:
        """How many of ``wanted`` checks in a row ``check`` would run before refusing one:
        a batch of checks runs that many, then calls ``settle``."""
        if self._delegate is not None:
            return self._delegate.runs_at_most(wanted)
        if not self.active or not self.refuse:
            return wanted
        return min(wanted, self.left())

    def settle(self) -> None:
        """After a batch of checks: fire the termination condition as ``check`` would have."""
        if self._delegate is not None:
            self._delegate.settle()
        elif self.active and self.spent():
            self._condition.terminate()

    @contextmanager
    def separately(self, max_checks: int) -> Iterator[CheckBudget]:
        """A budget of its own for the checks run inside (``max_checks``, refused past it),
        which then do not count against this one: the simplification of a found path is
        bounded on its own and leaves the query its checks for certification."""
        own = CheckBudget(self._count, max_checks=max_checks, safety_time_s=self.safety_time_s, refuse=True)
        self._delegate = own
        try:
            yield own
        finally:
            self._delegate = None
            self._first += own.used

    def condition(self) -> ob.PlannerTerminationCondition:
        """OMPL's termination condition for this query: the safety net, fired early by ``check``."""
        if self.spent():
            self._condition.terminate()
        return self._condition

    def failure(self) -> MotionStatus:
        """Why a query without an exact solution ended: TIMEOUT only when the safety net fired
        (BUDGET_EXHAUSTED also when a planner gave up before either)."""
        if not self.spent() and time.perf_counter() - self._began >= self.safety_time_s:
            return MotionStatus.TIMEOUT
        return MotionStatus.BUDGET_EXHAUSTED
