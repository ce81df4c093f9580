"""What an inverse-kinematics solve saw (``motion.arm.ik.InverseKinematics.report``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["IKReport"]


@dataclass
class IKReport:
    """What the last ``solve`` saw: reachable solutions that collided, and with what."""

    reachable: int = 0
    colliding_bodies: set[int] = field(default_factory=set)
    #: what each reachable solution hit, in the order found (a solution hitting only
    #: movable objects says "relocate them"; one hitting furniture says nothing of them)
    solution_hits: list[frozenset[int]] = field(default_factory=list)
    #: the joint vector of each of those solutions (same order): where the arm would have been
    solution_qs: list[np.ndarray] = field(default_factory=list)
    #: a solution's hand (what the end-effector link carries rigidly) hit a fixed obstacle:
    #: every solution would, so the search ended there (``CollisionChecker.hand_hits``)
    hand_blocked: bool = False
