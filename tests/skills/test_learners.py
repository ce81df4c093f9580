"""Watkins Q(lambda) and CQ(lambda) against values computed by hand, the mode switch at
exactly Lambda, and the parameter checks."""

import logging

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

from core.errors import KnowplanError, LearnerParamsError
from skills import AUTONOMOUS, SEMI_AUTONOMOUS, CQLambda, LearnerParams, QLambda, gather, run_episode

RIGHT, LEFT = 0, 1
P = LearnerParams(alpha=0.5, gamma=0.9, lam=0.5, epsilon=0.0)


class Chain(gym.Env):
    """s0 - s1 - s2: right moves on, left moves back (s0 stays); reaching s2 gives 1 and ends."""

    observation_space = spaces.Discrete(3)
    action_space = spaces.Discrete(2)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.s = 0
        return 0, {}

    def step(self, action):
        self.s = min(2, self.s + 1) if action == RIGHT else max(0, self.s - 1)
        done = self.s == 2
        return self.s, float(done), done, False, {"success": done}


class Script:
    """An advisor that answers a fixed list of actions, one a question."""

    def __init__(self, actions):
        self.actions = list(actions)

    def suggest(self, state):
        return self.actions.pop(0) if self.actions else None


def test_two_steps_by_hand():
    q = QLambda(3, 2, P)
    # step 1: delta = 0 + 0.9 * 0 - 0 = 0; e(s0,R) = 1, then decays to gamma * lambda = 0.45
    assert q.update(0, RIGHT, 0.0, 1, False, cut=False) == 0.0
    assert q.e[0, RIGHT] == pytest.approx(0.45)
    # step 2 (terminal): delta = 1 - 0 = 1; Q(s1,R) = 0.5 * 1 * 1, Q(s0,R) = 0.5 * 1 * 0.45
    assert q.update(1, RIGHT, 1.0, 2, True, cut=False) == 1.0
    assert q.q[1, RIGHT] == pytest.approx(0.5)
    assert q.q[0, RIGHT] == pytest.approx(0.225)
    assert not q.e.any()                       # a terminal step clears the traces


def test_exploratory_next_action_cuts_the_trace():
    cut, kept = QLambda(3, 2, P), QLambda(3, 2, P)
    for q in (cut, kept):
        q.q[1, RIGHT], q.q[0, RIGHT] = 0.5, 0.225
        # delta = 0 + 0.9 * 0.5 - 0.225 = 0.225; Q(s0,R) = 0.225 + 0.5 * 0.225 = 0.3375
        assert q.update(0, RIGHT, 0.0, 1, False, cut=q is cut) == pytest.approx(0.225)
        assert q.q[0, RIGHT] == pytest.approx(0.3375)
        # s1, LEFT (not greedy there) back to s0: delta = 0.9 * 0.3375 - 0 = 0.30375
        assert q.update(1, LEFT, 0.0, 0, False, cut=False) == pytest.approx(0.30375)
        assert q.q[1, LEFT] == pytest.approx(0.151875)
    assert cut.q[0, RIGHT] == pytest.approx(0.3375)                          # its trace was cut
    assert kept.q[0, RIGHT] == pytest.approx(0.3375 + 0.5 * 0.30375 * 0.45)  # still eligible


def test_accumulating_and_replacing_traces():
    acc, rep = QLambda(3, 2, P), QLambda(3, 2, LearnerParams(alpha=0.5, gamma=0.9, lam=0.5, traces="replacing"))
    for q in (acc, rep):
        q.update(0, LEFT, 0.0, 0, False, cut=False)     # s0 -> s0 twice: the pair is visited again
        q.update(0, LEFT, 0.0, 0, False, cut=False)
    assert acc.e[0, LEFT] == pytest.approx((0.45 + 1) * 0.45)
    assert rep.e[0, LEFT] == pytest.approx(0.45)


def test_run_episode_advice_cut_or_kept():
    """On the chain, advice LEFT at s1 (not greedy there) cuts the trace of (s0, R) under
    "cut" and keeps it under "keep"; the TD errors are the same as by hand above."""
    finals = {}
    for mode in ("cut", "keep"):
        params = LearnerParams(alpha=0.5, gamma=0.9, lam=0.5, epsilon=0.0, advice_traces=mode, threshold=1.0)
        learner = CQLambda(3, 2, params)
        learner.q[1, RIGHT] = 0.5                       # RIGHT is greedy in s1
        result = run_episode(learner, Chain(), advisor=Script([RIGHT, LEFT, RIGHT, RIGHT]))
        assert result.rewarded and result.advised == 4 and result.requests == 4
        assert result.mode == SEMI_AUTONOMOUS
        finals[mode] = learner.q.copy()
    # the advised LEFT's update (s1, L) -> s0 moves Q(s0, R) only when the trace is kept
    assert finals["keep"][0, RIGHT] > finals["cut"][0, RIGHT]


def test_mode_switch_at_exactly_lambda():
    learner = CQLambda(3, 2, LearnerParams(window_episodes=4, threshold=0.5, ask_without_history=False))
    assert learner.l_ave is None and learner.mode == AUTONOMOUS      # no history: stays autonomous
    for flag in (True, False, True):
        learner.end_episode(flag)
    assert learner.l_ave is None and not learner.wants_advice
    learner.end_episode(False)                                         # 2 of 4: L_ave = 0.5 = Lambda
    assert learner.l_ave == 0.5 and learner.mode == AUTONOMOUS
    learner.end_episode(False)                                         # window: F T F F -> 0.25 < 0.5
    assert learner.l_ave == 0.25 and learner.mode == SEMI_AUTONOMOUS
    asking = CQLambda(3, 2, LearnerParams(window_episodes=4, ask_without_history=True))
    assert asking.wants_advice                                         # asks from its first episode
    never = CQLambda(3, 2, LearnerParams(window_episodes=1, threshold=0.0))
    never.end_episode(False)
    assert never.mode == AUTONOMOUS                                    # Lambda = 0: never below it


def test_q_lambda_never_asks():
    learner = QLambda(3, 2, P)
    result = run_episode(learner, Chain(), advisor=Script([LEFT] * 10), max_steps=50)
    assert result.requests == 0 and result.mode == AUTONOMOUS


def test_invalid_and_missing_advice_leave_the_robot_autonomous(caplog):
    learner = CQLambda(3, 2, LearnerParams(epsilon=0.0, threshold=1.0))
    with caplog.at_level(logging.WARNING, logger="skills.advisors"):
        result = run_episode(learner, Chain(), advisor=Script([7, "left", None]), max_steps=50)
    assert result.requests >= 3 and result.unanswered == result.requests and result.advised == 0
    assert "action 7, which does not exist" in caplog.text
    assert "'left'" in caplog.text
    assert result.rewarded                                              # it went on by itself


def test_advice_budget_bounds_the_questions():
    learner = CQLambda(3, 2, LearnerParams(epsilon=0.0, threshold=1.0, advice_steps=3))
    result = run_episode(learner, Chain(), advisor=Script([LEFT] * 100), max_steps=200)
    assert result.requests == 3 and result.advised == 3 and result.rewarded


def test_gather_takes_the_best_of_the_peers():
    lead, a, b = QLambda(3, 2), QLambda(3, 2), QLambda(3, 2)
    a.q[0, 0], b.q[0, 0], b.q[1, 1], lead.q[2, 0] = 0.4, 0.7, -0.5, 0.2
    gather(lead, [a, b])
    assert lead.q[0, 0] == 0.7 and lead.q[1, 1] == 0.0 and lead.q[2, 0] == 0.2
    assert a.q[0, 0] == 0.4                                             # the peers keep theirs
    with pytest.raises(LearnerParamsError, match="shape"):
        gather(lead, [QLambda(4, 2)])


@pytest.mark.parametrize("field, value", [
    ("lam", 1.5), ("lam", -0.1), ("threshold", 1.01), ("threshold", -1.0), ("alpha", 0.0), ("alpha", 2.0),
    ("gamma", 1.5), ("window_episodes", 0), ("window_episodes", 2.5), ("epsilon", float("nan")),
    ("advice_traces", "sometimes"), ("traces", "dutch"), ("advice_steps", 0), ("ask_without_history", "yes"),
])
def test_bad_params_name_the_value(field, value):
    with pytest.raises(LearnerParamsError) as error:
        LearnerParams(**{field: value})
    assert field in str(error.value) and str(value)[:4] in str(error.value)
    assert isinstance(error.value, KnowplanError)


def test_params_from_mapping():
    assert LearnerParams.from_mapping({"lam": 0.25, "window_episodes": 3}).lam == 0.25
    with pytest.raises(LearnerParamsError, match="unknown learner parameters \\['lambda'\\]"):
        LearnerParams.from_mapping({"lambda": 0.5})
    with pytest.raises(LearnerParamsError, match="window_episodes: expected an integer"):
        LearnerParams.from_mapping({"window_episodes": "2"})
    with pytest.raises(LearnerParamsError, match="n_states"):
        QLambda(0, 4)


def test_paper_defaults():
    p = LearnerParams()
    assert (p.alpha, p.gamma, p.lam, p.window_episodes) == (0.95, 0.99, 0.5, 2)
    assert np.all(QLambda(5, 4).q == 0)


def test_console_and_limited_advisors():
    import threading

    from skills import ConsoleAdvisor, LimitedAdvisor
    lines = iter(["b, 0", "", "jump"])
    console = ConsoleAdvisor(["s0", "s1"], ["a", "b"], read=lambda prompt: next(lines), write=lambda text: None)
    assert console.suggest(1) == [1, 0]
    assert console.suggest(1) is None                                  # an empty line: no answer
    assert console.suggest(1) is None                                  # names no action: ignored

    release = threading.Event()

    class Slow:
        def suggest(self, state):
            release.wait(5)
            return 1

    limited = LimitedAdvisor(Slow(), 0.2)
    assert limited.suggest(0) is None and limited.late == 1            # no answer in time: autonomous
    assert limited.suggest(0) is None and limited.late == 2            # still pending: not asked again
    release.set()
    with pytest.raises(KnowplanError, match="limit_s"):
        LimitedAdvisor(Slow(), 0)
