"""Tabular Watkins Q(lambda) and the seed's CQ(lambda) (Kartoun, Stern, Edan; Fig. 1).

``QLambda`` is Watkins's Q(lambda) (Sutton and Barto, 7.6): epsilon-greedy, eligibility
traces decayed by gamma * lambda after a greedy next action and cut to zero after an
exploratory one. ``CQLambda`` adds the seed's switch of mode: it keeps the rewarded flags
of its last N episodes; their mean L_ave below the threshold Lambda makes it
semi-autonomous (it asks its advisor and takes the suggested policy), at or above Lambda
it is autonomous. ``gather`` is the multi-learner CQ(lambda) of the 11x11 experiments:
one learner takes, for every state-action pair, the best Q-value of its peers (eq. 4).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from core.errors import LearnerParamsError, shown
from skills.params import LearnerParams

AUTONOMOUS = "autonomous"
SEMI_AUTONOMOUS = "semi-autonomous"


class QLambda:
    """Watkins Q(lambda) over ``n_states`` x ``n_actions`` (both positive integers).

    ``seed`` seeds the generator of exploration and of tie breaking between equal values."""

    def __init__(self, n_states: int, n_actions: int, params: LearnerParams | None = None, *, seed: int = 0):
        for name, value in (("n_states", n_states), ("n_actions", n_actions)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise LearnerParamsError(f"{type(self).__name__}.{name}: expected an integer >= 1, got {shown(value)}")
        self.params = params or LearnerParams()
        if not isinstance(self.params, LearnerParams):
            raise LearnerParamsError(f"{type(self).__name__}.params: expected LearnerParams, got {shown(self.params)}")
        self.n_states, self.n_actions = int(n_states), int(n_actions)
        self.q = np.zeros((self.n_states, self.n_actions))
        self.e = np.zeros_like(self.q)
        self.rng = np.random.default_rng(seed)
        self.epsilon = self.params.epsilon
        self.episodes = 0

    # ------------------------------------------------------------ acting
    def greedy(self, state: int) -> int:
        """A best action in ``state``; ties are broken by the seeded generator."""
        row = self.q[state]
        best = np.flatnonzero(row == row.max())
        return int(best[0] if len(best) == 1 else self.rng.choice(best))

    def best_action(self, state: int) -> int:
        """The lowest-indexed best action: the deterministic policy that is evaluated and saved."""
        return int(np.argmax(self.q[state]))

    def is_greedy(self, state: int, action: int) -> bool:
        """Whether ``action`` ties for the best value in ``state`` (Watkins keeps the traces then)."""
        return bool(self.q[state, action] >= self.q[state].max())

    def choose(self, state: int) -> int:
        """Epsilon-greedy: a random action with probability epsilon, else a greedy one."""
        if self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.n_actions))
        return self.greedy(state)

    def policy(self) -> np.ndarray:
        """The greedy action of every state (lowest index on ties)."""
        return np.argmax(self.q, axis=1)

    # ---------------------------------------------------------- learning
    def begin_episode(self) -> None:
        self.e[:] = 0.0

    def update(self, state: int, action: int, reward: float, next_state: int, terminal: bool, *,
               cut: bool) -> float:
        """One Watkins step; returns the TD error delta.

        delta = r + gamma * max_a Q(s', a) - Q(s, a) (r - Q(s, a) at a terminal s'); the
        pair's trace is raised (accumulating: +1, replacing: set to 1), every value moves by
        alpha * delta * e, then the traces decay by gamma * lambda, or are cut to zero when
        ``cut`` (the next action is exploratory)."""
        p = self.params
        target = reward if terminal else reward + p.gamma * float(self.q[next_state].max())
        delta = target - float(self.q[state, action])
        if p.traces == "replacing":
            self.e[state, action] = 1.0
        else:
            self.e[state, action] += 1.0
        self.q += p.alpha * delta * self.e
        if cut or terminal:
            self.e[:] = 0.0
        else:
            self.e *= p.gamma * p.lam
        return delta

    def end_episode(self, rewarded: bool) -> None:
        """Count the episode and decay epsilon (``rewarded`` is used by ``CQLambda``)."""
        self.episodes += 1
        p = self.params
        self.epsilon = max(p.epsilon_min, self.epsilon * p.epsilon_decay)

    @property
    def wants_advice(self) -> bool:
        """A plain Q(lambda) learner never asks."""
        return False

    @property
    def mode(self) -> str:
        return AUTONOMOUS


class CQLambda(QLambda):
    """CQ(lambda) with a human (Fig. 1): asks while L_ave, the rate of rewarded episodes over
    the last N (``params.window_episodes``), is below Lambda (``params.threshold``)."""

    def __init__(self, n_states: int, n_actions: int, params: LearnerParams | None = None, *, seed: int = 0):
        super().__init__(n_states, n_actions, params, seed=seed)
        self.history: deque[bool] = deque(maxlen=self.params.window_episodes)

    @property
    def l_ave(self) -> float | None:
        """Mean of the rewarded flags of the last N episodes; None before N episodes."""
        if len(self.history) < self.params.window_episodes:
            return None
        return sum(self.history) / len(self.history)

    @property
    def wants_advice(self) -> bool:
        level = self.l_ave
        if level is None:
            return self.params.ask_without_history
        return level < self.params.threshold

    @property
    def mode(self) -> str:
        return SEMI_AUTONOMOUS if self.wants_advice else AUTONOMOUS

    def end_episode(self, rewarded: bool) -> None:
        super().end_episode(rewarded)
        self.history.append(bool(rewarded))


def gather(gatherer: QLambda, peers) -> None:
    """Multi-learner CQ(lambda): ``gatherer`` takes the best Q-value of itself and its peers
    for every state-action pair; the peers keep theirs (they do not gain from it)."""
    for peer in peers:
        if peer.q.shape != gatherer.q.shape:
            raise LearnerParamsError(f"gather: a peer's table has shape {peer.q.shape}, "
                                     f"the gatherer's {gatherer.q.shape}")
        np.maximum(gatherer.q, peer.q, out=gatherer.q)
