"""Advisors: who a CQ(lambda) learner asks when it is semi-autonomous.

An advisor has ``suggest(state)``: it answers an action (an integer), a policy (a list of
actions to take from this state on, one a step) or None (no answer). It may answer
nothing, slowly, or wrongly; the learner then stays autonomous for that step and the
episode's record says so (``skills.training.EpisodeResult``). ``ScriptedAdvisor`` is a
human model of configurable quality for tests and benchmarks; ``LimitedAdvisor`` puts a
time limit on a human one (the console prompt, the web page): waiting for a person is the
one place where a limit in seconds is the right one.
"""

from __future__ import annotations

import logging
import queue
import threading
from typing import Protocol, Sequence, runtime_checkable

import numpy as np

from core.errors import SkillError, shown

log = logging.getLogger(__name__)

QUALITIES = ("optimal", "noisy", "wrong", "silent")


@runtime_checkable
class Advisor(Protocol):
    def suggest(self, state: int) -> int | Sequence[int] | None:
        """An action, a policy (actions from ``state`` on) or None."""


class ScriptedAdvisor:
    """A human model of quality ``optimal`` (answers ``expert[state]``), ``noisy`` (a random
    action with probability ``noise``, else the expert's), ``wrong`` (always an action that is
    not the expert's) or ``silent`` (never answers).

    ``expert``: the good action of each state (a sequence indexed by state); ``n_actions``:
    how many actions exist; ``policy_steps``: answer that many actions at once (a policy:
    the expert's action repeated is not a policy, so ``expert_policy(state)`` may give the
    sequence instead)."""

    def __init__(self, quality: str, expert: Sequence[int], n_actions: int, *, noise: float = 0.3, seed: int = 0,
                 expert_policy=None):
        if quality not in QUALITIES:
            raise SkillError(f"ScriptedAdvisor.quality: expected one of {list(QUALITIES)}, got {shown(quality)}")
        if isinstance(noise, bool) or not isinstance(noise, (int, float)) or not 0.0 <= noise <= 1.0:
            raise SkillError(f"ScriptedAdvisor.noise: expected a probability in [0, 1], got {shown(noise)}")
        if isinstance(n_actions, bool) or not isinstance(n_actions, (int, np.integer)) or n_actions < 2:
            raise SkillError(f"ScriptedAdvisor.n_actions: expected an integer >= 2, got {shown(n_actions)}")
        self.quality = quality
        self.expert = [int(a) for a in expert]
        self.n_actions = int(n_actions)
        self.noise = float(noise)
        self.rng = np.random.default_rng(seed)
        self.expert_policy = expert_policy
        self.asked = 0

    def suggest(self, state: int):
        self.asked += 1
        if self.quality == "silent":
            return None
        if self.expert_policy is not None and self.quality == "optimal":
            return list(self.expert_policy(state))
        good = self.expert[state]
        if self.quality == "optimal":
            return good
        if self.quality == "noisy":
            return int(self.rng.integers(self.n_actions)) if self.rng.random() < self.noise else good
        others = [a for a in range(self.n_actions) if a != good]
        return int(self.rng.choice(others))


class LimitedAdvisor:
    """``advisor`` with an answer limit of ``limit_s`` seconds: a late answer is dropped (None)
    and counted in ``late``; the question is not asked again while the first is pending."""

    def __init__(self, advisor: Advisor, limit_s: float):
        if isinstance(limit_s, bool) or not isinstance(limit_s, (int, float)) or not limit_s > 0:
            raise SkillError(f"LimitedAdvisor.limit_s: expected a positive number of seconds, got {shown(limit_s)}")
        self.advisor = advisor
        self.limit_s = float(limit_s)
        self.late = 0
        self._pending: threading.Thread | None = None

    def suggest(self, state: int):
        if self._pending is not None and self._pending.is_alive():
            self.late += 1
            return None
        answers: queue.Queue = queue.Queue(maxsize=1)

        def ask():
            try:
                answers.put(self.advisor.suggest(state))
            except (EOFError, KeyboardInterrupt, OSError) as failure:  # a closed console or page: no answer
                log.warning("advisor failed to answer state %s: %s", state, failure)
                answers.put(None)

        self._pending = threading.Thread(target=ask, daemon=True)
        self._pending.start()
        try:
            return answers.get(timeout=self.limit_s)
        except queue.Empty:
            self.late += 1
            log.info("advisor gave no answer for state %s within %.1f s: the robot stays autonomous",
                     state, self.limit_s)
            return None


class ConsoleAdvisor:
    """A person at the console: shown the state, they type an action (its name or index) or a
    policy (names separated by commas); an empty line is no answer. Wrap it in a
    ``LimitedAdvisor`` so a person who does not answer leaves the robot autonomous."""

    def __init__(self, state_names, action_names, *, read=input, write=print):
        self.state_names, self.action_names = list(state_names), list(action_names)
        self.read, self.write = read, write

    def suggest(self, state: int):
        self.write(f"the robot asks for advice in state {self.state_names[state]} ({state}); actions: "
                   f"{', '.join(self.action_names)}")
        text = self.read("advice (an action, a policy a,b,c, or empty): ").strip()
        if not text:
            return None
        answer = []
        for word in (w.strip() for w in text.split(",")):
            if word.isdigit():
                answer.append(int(word))
            elif word in self.action_names:
                answer.append(self.action_names.index(word))
            else:
                log.warning("advice %s names no action: ignored", shown(word))
                return None
        return answer


def check_advice(answer, n_actions: int) -> list[int] | None:
    """The advisor's answer as a list of valid actions, or None (logged) when it names an
    action that does not exist or is not an action at all."""
    if answer is None:
        return None
    items = [answer] if isinstance(answer, (int, np.integer)) and not isinstance(answer, bool) else answer
    if not isinstance(items, (list, tuple)) or not items:
        log.warning("advisor answered %s, not an action or a list of actions: ignored", shown(answer))
        return None
    for action in items:
        if isinstance(action, bool) or not isinstance(action, (int, np.integer)) or not 0 <= action < n_actions:
            log.warning("advisor answered action %s, which does not exist (actions 0..%d): advice ignored",
                        shown(action), n_actions - 1)
            return None
    return [int(a) for a in items]
