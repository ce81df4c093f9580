"""OMPL motion checks through the sphere model, one vectorised call per motion.

OMPL's ``DiscreteMotionValidator`` asks the validity checker state by state along a motion,
one Python call each. The sphere model is cheap per configuration only when it is given
many at once, so ``SphereMotionValidator`` checks the same states (``validSegmentCount``
pieces, the end state included, the start assumed valid like OMPL does) in one
``SphereChecker.all_valid`` call. Every state counts as one validity check, and the
query's ``CheckBudget`` refuses a motion whose states no longer fit in it (and fires its
termination condition), as it refuses single checks.

Only the two-state ``checkMotion(s1, s2)`` can be written in Python: the overload that
reports the last valid state passes a pair the bindings copy. ``BATCH_PLANNERS`` lists the
planners whose solve calls only the two-state form (OMPL sources: RRTConnect, RRT,
PRM/PRMstar, RRTstar, EST/BiEST); the KPIECE family uses the other one and keeps OMPL's
own validator (state by state through the sphere model).
"""

from __future__ import annotations

import numpy as np
import ompl.base as ob

from kb.errors import BackendError

BATCH_PLANNERS = frozenset({"RRTConnect", "RRT", "PRM", "PRMstar", "RRTstar", "EST", "BiEST"})


class SphereMotionValidator(ob.MotionValidator):
    """``checkMotion(s1, s2)`` with one vectorised sphere test for all states of the motion."""

    def __init__(self, info: ob.SpaceInformation, spheres, budget, dimension: int):
        super().__init__(info)
        self._space = info.getStateSpace()
        self._spheres, self._budget, self._n = spheres, budget, int(dimension)

    def checkMotion(self, *states) -> bool:  # noqa: N802 (OMPL's name)
        if len(states) != 2:
            raise BackendError("SphereMotionValidator: only checkMotion(s1, s2) is supported; "
                               f"the planner asked for the {len(states)}-argument form (see BATCH_PLANNERS)")
        s1, s2 = states
        budget = self._budget
        pieces = max(1, int(self._space.validSegmentCount(s1, s2)))
        if budget.active and pieces > budget.left():  # refused whole, so the count never passes the budget
            budget.exhaust()
            return False
        a = np.array([s1[i] for i in range(self._n)])
        b = np.array([s2[i] for i in range(self._n)])
        t = np.arange(1, pieces + 1) / pieces
        valid = self._spheres.all_valid(a + (b - a) * t[:, None])
        if budget.active and budget.spent():
            budget.exhaust()
        return valid
