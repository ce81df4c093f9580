"""OMPL motion checks through the sphere model, one Python call per motion.

OMPL's ``DiscreteMotionValidator`` asks the validity checker state by state along a motion,
one call from C++ into Python each (a few microseconds, as much as the compiled sphere
test itself). ``SphereMotionValidator`` computes the same states (``validSegmentCount``
pieces, the end state included, the start assumed valid like OMPL does) in numpy and
walks them in OMPL's order (``discrete_order``) through the sphere model's ``is_valid``
(PyBullet only where the spheres raise an alarm), stopping at the first invalid one. Each state walked
counts as one validity check and passes the query's ``CheckBudget`` like a single check,
so a query makes the same decisions and counts the same checks as with the exact checker
alone (``tests/motion/test_spheres.py`` compares the paths).

Only the two-state ``checkMotion(s1, s2)`` can be written in Python: the overload that
reports the last valid state passes a pair the bindings copy. ``BATCH_PLANNERS`` lists the
planners whose solve calls only the two-state form (OMPL sources: RRTConnect, RRT,
PRM/PRMstar, RRTstar, EST/BiEST); the KPIECE family uses the other one and keeps OMPL's
own validator (state by state through the sphere model).
"""

from __future__ import annotations

from collections import deque

import numpy as np
import ompl.base as ob

from core.errors import BackendError

BATCH_PLANNERS = frozenset({"RRTConnect", "RRT", "PRM", "PRMstar", "RRTstar", "EST", "BiEST"})


class SphereMotionValidator(ob.MotionValidator):
    """``checkMotion(s1, s2)``: the states of the motion checked in OMPL's order in one Python call."""

    def __init__(self, info: ob.SpaceInformation, spheres, budget, dimension: int):
        super().__init__(info)
        self._space = info.getStateSpace()
        self._spheres, self._budget, self._n = spheres, budget, int(dimension)

    def checkMotion(self, *states) -> bool:  # noqa: N802 (OMPL's name)
        if len(states) != 2:
            raise BackendError("SphereMotionValidator: only checkMotion(s1, s2) is supported; "
                               f"the planner asked for the {len(states)}-argument form (see BATCH_PLANNERS)")
        s1, s2 = states
        pieces = max(1, int(self._space.validSegmentCount(s1, s2)))
        a = np.array([s1[i] for i in range(self._n)])
        b = np.array([s2[i] for i in range(self._n)])
        order = discrete_order(pieces)
        configurations = a + (b - a) * (order / pieces)[:, None]  # OMPL's interpolation, term for term
        configurations[0] = b  # OMPL checks the end state itself (a + (b - a) may differ from b in the last bit)
        return self._spheres.states_valid(configurations, self._budget)


def discrete_order(pieces: int) -> np.ndarray:
    """The order in which OMPL's ``DiscreteMotionValidator`` checks the states ``k / pieces``
    of a motion: the end first, then the middles of a queue of halved intervals."""
    order, queue = [pieces], deque([(1, pieces - 1)] if pieces >= 2 else [])
    while queue:
        first, last = queue.popleft()
        middle = (first + last) // 2
        order.append(middle)
        if first < middle:
            queue.append((first, middle - 1))
        if last > middle:
            queue.append((middle + 1, last))
    return np.array(order, float)
