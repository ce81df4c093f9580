"""Running learners on Gymnasium environments: episodes, advice, curves, sharing.

``run_episode`` is one learning episode of Fig. 1: the learner (autonomous or, when it
wants advice and has an advisor, semi-autonomous) picks each action, the environment
answers, Watkins's update follows. An advised action enters as ``params.advice_traces``
says ("cut": like any non-greedy action it cuts the traces; "keep": the traces run through
it). ``train`` runs episodes and records after each the return of the greedy policy
(``greedy_return``), the learning curve. ``train_shared`` is the multi-learner CQ(lambda).
Every limit counts steps or episodes, never seconds, so a seed gives the same curve on a
busy machine.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from core.errors import SkillError, shown
from skills.advisors import check_advice
from skills.learners import QLambda, gather

log = logging.getLogger(__name__)


@dataclass
class EpisodeResult:
    """What one learning episode did. ``rewarded``: it ended in success (the env's
    ``terminated`` with ``info["success"]``); ``requests``: questions asked; ``advised``:
    steps taken on advice; ``unanswered``: questions without a usable answer (silent, late
    or invalid: the robot stayed autonomous for them)."""

    episode: int
    steps: int
    total_reward: float
    rewarded: bool
    mode: str
    requests: int = 0
    advised: int = 0
    unanswered: int = 0
    info: dict = field(default_factory=dict)


class _Chooser:
    """Picks the next action: the pending advised policy, a new answer, or the learner's own."""

    def __init__(self, learner: QLambda, advisor, asking: bool):
        self.learner, self.advisor, self.asking = learner, advisor, asking
        self.pending: list[int] = []
        self.requests = self.advised = self.unanswered = 0

    def __call__(self, state: int) -> tuple[int, bool]:
        if self.asking and not self.pending and self.requests < self.learner.params.advice_steps:
            self.requests += 1
            answer = check_advice(self.advisor.suggest(int(state)), self.learner.n_actions)
            if answer is None:
                self.unanswered += 1
            else:
                self.pending = answer
        if self.pending and self.advised < self.learner.params.advice_steps:
            self.advised += 1
            return self.pending.pop(0), True
        return self.learner.choose(int(state)), False


def run_episode(learner: QLambda, env, *, advisor=None, seed: int | None = None, episode: int = 0,
                max_steps: int = 10_000) -> EpisodeResult:
    """One learning episode on ``env`` (a Gymnasium env with discrete observations and actions).

    ``max_steps`` bounds the episode if the env has no limit of its own (a truncated episode
    is not rewarded)."""
    asking = advisor is not None and learner.wants_advice
    mode = learner.mode if advisor is not None else "autonomous"
    choose = _Chooser(learner, advisor, asking)
    keep = learner.params.advice_traces == "keep"
    state, info = env.reset(seed=seed)
    learner.begin_episode()
    action, _ = choose(state)
    total, steps, terminated = 0.0, 0, False
    while steps < max_steps:
        next_state, reward, terminated, truncated, info = env.step(action)
        steps += 1
        total += float(reward)
        if terminated or truncated:
            learner.update(int(state), action, float(reward), int(next_state), bool(terminated), cut=True)
            break
        next_action, advised = choose(next_state)
        cut = not learner.is_greedy(int(next_state), next_action) and not (advised and keep)
        learner.update(int(state), action, float(reward), int(next_state), False, cut=cut)
        state, action = next_state, next_action
    rewarded = bool(terminated and info.get("success", True))
    if asking and choose.unanswered == choose.requests:
        log.info("episode %d: the advisor answered none of %d questions; the robot stayed autonomous",
                 episode, choose.requests)
    learner.end_episode(rewarded)
    return EpisodeResult(episode, steps, total, rewarded, mode, choose.requests, choose.advised, choose.unanswered,
                         {k: v for k, v in info.items() if isinstance(v, (int, float, str, bool))})


def greedy_return(learner: QLambda, env, *, seed: int | None = None, max_steps: int = 1_000,
                  gamma: float | None = None) -> float:
    """Discounted return of the learner's deterministic greedy policy (no learning, no
    exploration) from the env's reset; ``gamma`` defaults to the learner's."""
    gamma = learner.params.gamma if gamma is None else gamma
    state, _ = env.reset(seed=seed)
    total, discount = 0.0, 1.0
    for _ in range(max_steps):
        state, reward, terminated, truncated, _ = env.step(learner.best_action(int(state)))
        total += discount * float(reward)
        discount *= gamma
        if terminated or truncated:
            break
    return total


@dataclass
class TrainingRun:
    """A learner's training: the per-episode records and the greedy return after each."""

    results: list[EpisodeResult]
    curve: list[float]

    @property
    def advice_requests(self) -> int:
        return sum(r.requests for r in self.results)

    @property
    def unanswered(self) -> int:
        return sum(r.unanswered for r in self.results)

    def episodes_to(self, level: float) -> int | None:
        """The first episode (1-based) after which the greedy return reached ``level``."""
        for index, value in enumerate(self.curve):
            if value >= level - 1e-12:
                return index + 1
        return None


def _check_episodes(episodes) -> int:
    if isinstance(episodes, bool) or not isinstance(episodes, (int, np.integer)) or episodes < 1:
        raise SkillError(f"episodes: expected an integer >= 1, got {shown(episodes)}")
    return int(episodes)


def train(learner: QLambda, env, episodes: int, *, advisor=None, seed: int = 0, eval_env=None,
          max_steps: int = 10_000, eval_steps: int = 1_000, until: float | None = None) -> TrainingRun:
    """``episodes`` learning episodes (episode k reset with seed ``seed + k``), the greedy
    return after each measured on ``eval_env`` (default: ``env``); ``until``: stop once the
    greedy return reaches it."""
    episodes = _check_episodes(episodes)
    results, curve = [], []
    for k in range(episodes):
        results.append(run_episode(learner, env, advisor=advisor, seed=seed + k, episode=k, max_steps=max_steps))
        curve.append(greedy_return(learner, eval_env or env, seed=seed + k, max_steps=eval_steps))
        if until is not None and curve[-1] >= until - 1e-12:
            break
    return TrainingRun(results, curve)


def train_shared(learners, envs, episodes: int, *, gatherer: int = 0, seed: int = 0, advisor=None,
                 eval_env=None, max_steps: int = 10_000, eval_steps: int = 1_000,
                 until: float | None = None) -> TrainingRun:
    """Multi-learner CQ(lambda): every learner runs one episode in its own env per round;
    every ``share_every_episodes`` rounds the gatherer takes its peers' best Q-values
    (``learners.gather``). Returns the gatherer's run (the others' are not recorded)."""
    episodes = _check_episodes(episodes)
    if len(learners) != len(envs) or not learners:
        raise SkillError(f"train_shared: expected one env per learner, got {len(learners)} learners "
                         f"and {len(envs)} envs")
    if not 0 <= gatherer < len(learners):
        raise SkillError(f"train_shared.gatherer: expected an index in 0..{len(learners) - 1}, got {shown(gatherer)}")
    lead = learners[gatherer]
    peers = [l for i, l in enumerate(learners) if i != gatherer]
    results, curve = [], []
    for k in range(episodes):
        for index, (learner, env) in enumerate(zip(learners, envs)):
            result = run_episode(learner, env, advisor=advisor if index == gatherer else None,
                                 seed=seed + 1000 * index + k, episode=k, max_steps=max_steps)
            if index == gatherer:
                results.append(result)
        if (k + 1) % lead.params.share_every_episodes == 0:
            gather(lead, peers)
        curve.append(greedy_return(lead, eval_env or envs[gatherer], seed=seed + k, max_steps=eval_steps))
        if until is not None and curve[-1] >= until - 1e-12:
            break
    return TrainingRun(results, curve)
