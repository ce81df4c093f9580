"""A seeded simulated user who answers the robot's test actions (seed 000, chapter 5).

The thesis's robot performs test actions (take the candidate up, hold it toward the user)
and reads the user's reaction to learn what was meant. Here the user is a model: it wants one
item class or instance and accepts a shown candidate when the candidate is what it wants
(the candidate's class or one of its superclasses named, or the instance itself). With
``slip`` > 0 it answers wrongly with that probability, drawn from its own seeded generator,
so a run with the same seed gives the same answers.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Callable, Iterable

from core.errors import OptionError, shown


@dataclass(frozen=True)
class UserResponse:
    """The user's answer to one shown candidate."""

    candidate: str
    accepted: bool
    said: str


class SimulatedUser:
    """A user who wants ``wants`` (an item class or an instance id).

    ``classes_of(instance)`` gives the instance's class and all its superclasses (the KB's
    ontology); it is passed in so the model needs no KB of its own.
    """

    def __init__(self, wants: str, *, seed: int = 0, slip: float = 0.0):
        if not isinstance(wants, str) or not wants.strip():
            raise OptionError(f"simulated user: wants: expected an item class or instance name, got {shown(wants)}")
        if isinstance(slip, bool) or not isinstance(slip, (int, float)) or not 0.0 <= slip <= 1.0:
            raise OptionError(f"simulated user: slip: expected a probability in 0..1, got {shown(slip)}")
        self.wants, self.slip = wants.strip(), float(slip)
        self._random = random.Random(seed)

    def respond(self, candidate: str, classes_of: Callable[[str], Iterable[str]]) -> UserResponse:
        """Accept or reject ``candidate``, an instance the robot holds toward the user."""
        wanted = candidate == self.wants or self.wants in set(classes_of(candidate))
        slipped = self.slip > 0.0 and self._random.random() < self.slip
        accepted = wanted != slipped
        said = "yes, that one" if accepted else "no, not that one"
        return UserResponse(candidate, accepted, said)
