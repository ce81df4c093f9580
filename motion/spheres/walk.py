"""The sphere test over many configurations in one compiled call (``sphere_kernel``'s test, row by row).

A motion check asks the test at every state along the motion; called state by state from
Python, each call paid ~10 us of Python around ~10 us of test. ``first_alarm`` walks the
states in machine code and stops at the first one the spheres do not clear: the caller
asks PyBullet only there (``SphereChecker.states_valid``).
"""

from __future__ import annotations

from motion.spheres.numba_cache import compiled
from motion.spheres.kernel import check_configuration

__all__ = ["check_many", "first_alarm"]


@compiled
def check_many(configurations, floats, ints, out, obstacle_any, pairs):
    """``check_configuration`` for each row: ``obstacle_any`` (N,) and ``pairs`` (N, S + T) alarms."""
    start = out.shape[0] - pairs.shape[1]
    for n in range(configurations.shape[0]):
        outside = check_configuration(configurations[n], floats, ints, out, False) < 0
        obstacle_any[n] = 1 if outside or out[:start].any() else 0
        pairs[n] = out[start:]


@compiled
def first_alarm(configurations, begin, end, floats, ints, out) -> int:
    """The first row in ``begin .. end - 1`` the sphere test does not clear (an alarm, or
    outside the joint limits), or ``end``; ``out`` is left as ``check_configuration`` with
    ``stop`` left it at that row."""
    for n in range(begin, end):
        if check_configuration(configurations[n], floats, ints, out, True) != 0:
            return n
    return end
