"""How fast a body moves along an edge near one configuration: longer certified steps.

Certification (``certify``) bounds how far any point of a body moves along an edge by its
Lipschitz rate ``R = sum_j L_j |dq_j|`` (``MotionBounds``: ``L_j`` the chain length from
joint ``j`` to the body), which holds everywhere on the edge but is loose: joints that
turn the same point in opposite directions add up instead of cancelling (a straight
approach into a shelf cell moves the hand ~10 cm while ``R`` says ~25 cm). At a probe
configuration the body's actual speed is known exactly from the joints' world axes:

    v(P) = sum_j dq_j a_j x (P - o_j),  so every point of a body within its bounding
    sphere (centre c, radius r) moves at most  V = |v(c)| + |w| r,  w = sum_j dq_j a_j.

Along the edge the speed changes by at most ``A = 3 W R`` per unit of edge (``W = sum_j
|dq_j|`` over the joints that move the body; from d2P/dt2 = sum_j dq_j [da_j/dt x (P - o_j)
+ a_j x (dP/dt - do_j/dt)] with |da_j/dt| <= W, |P - o_j| <= L_j and |dP/dt - do_j/dt| <=
W L_j + R). So within ``u`` of the probe no point moves more than ``V u + A u^2 / 2``, and
also no more than ``R u``: a stretch is free when either stays below the slack, and the
longer of the two stretches is taken (``stretch``). A pair of bodies is the same seen
from the upstream one: only the joints between them count (``target_stop``). Bodies moved
by a prismatic joint keep the Lipschitz rate alone (``speed`` < 0).
"""

from __future__ import annotations

import math

from motion.spheres.numba_cache import compiled
from motion.spheres.kernel import AXES, BOUND_RADIUS, BOUNDS, FRAMES, GROUP_FRAME, PARENT, PRISMATIC, slot_view

__all__ = ["body_speeds", "least_stretch", "stretch"]

FAR = 1e9


@compiled
def body_speeds(dq, floats, ints, target_group, target_stop, speeds):
    """``speeds[t]``: the fastest any point of target ``t``'s group ``target_group[t]`` moves
    per unit of the edge ``dq`` at the configuration ``sphere_kernel.prepare`` last placed,
    by the joints from its frame up to (not including) frame ``target_stop[t]`` (-1: all;
    a pair: the upstream body's frame); -1 for no group, or one a prismatic joint moves."""
    frames, parent, axes = slot_view(floats, ints, FRAMES), slot_view(ints, ints, PARENT), slot_view(floats, ints, AXES)
    prismatic, group_frame = slot_view(ints, ints, PRISMATIC), slot_view(ints, ints, GROUP_FRAME)
    bounds, bound_radius = slot_view(floats, ints, BOUNDS), slot_view(floats, ints, BOUND_RADIUS)
    for t in range(target_group.shape[0]):
        g = target_group[t]
        speeds[t] = -1.0
        if g < 0:
            continue
        cx, cy, cz = bounds[3 * g], bounds[3 * g + 1], bounds[3 * g + 2]
        vx = vy = vz = wx = wy = wz = 0.0
        f, stop, revolute = group_frame[g], target_stop[t], True
        while f >= 0 and f != stop:
            if prismatic[f]:
                revolute = False
                break
            m = 12 * f  # joint f's child frame (3x4, row-major): its axis turned into the world, its origin
            ax = frames[m] * axes[3 * f] + frames[m + 1] * axes[3 * f + 1] + frames[m + 2] * axes[3 * f + 2]
            ay = frames[m + 4] * axes[3 * f] + frames[m + 5] * axes[3 * f + 1] + frames[m + 6] * axes[3 * f + 2]
            az = frames[m + 8] * axes[3 * f] + frames[m + 9] * axes[3 * f + 1] + frames[m + 10] * axes[3 * f + 2]
            rx, ry, rz = cx - frames[m + 3], cy - frames[m + 7], cz - frames[m + 11]
            vx += dq[f] * (ay * rz - az * ry)
            vy += dq[f] * (az * rx - ax * rz)
            vz += dq[f] * (ax * ry - ay * rx)
            wx, wy, wz = wx + dq[f] * ax, wy + dq[f] * ay, wz + dq[f] * az
            f = parent[f]
        if revolute:
            speeds[t] = math.sqrt(vx * vx + vy * vy + vz * vz) + math.sqrt(wx * wx + wy * wy + wz * wz) * bound_radius[g]


@compiled
def stretch(slack, rate, speed, accel) -> float:
    """How far (in fractions of the edge) either side of the probe a body with ``slack``
    metres to spare stays clear: ``slack / rate``, or where ``speed u + accel u^2 / 2``
    reaches the slack when that is farther."""
    linear = slack / rate
    if slack <= 0.0 or speed < 0.0:
        return linear
    if accel <= 0.0:
        return max(linear, slack / speed) if speed > 0.0 else FAR
    return max(linear, 2.0 * slack / (speed + math.sqrt(speed * speed + 2.0 * accel * slack)))


@compiled
def least_stretch(distances, margins, rates, speeds, accels) -> float:
    """The least ``stretch`` of the targets that move (``rates`` > 0); FAR when none does."""
    step = FAR
    for t in range(distances.shape[0]):
        if rates[t] > 0.0:
            step = min(step, stretch(distances[t] - margins[t], rates[t], speeds[t], accels[t]))
    return step
