"""The 11x11 grid of the seed: the Gymnasium contract, and the orderings the seed reports
(seeded, averaged over a few seeds, asserting the order and never a time)."""

import functools

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from core.errors import SkillError
from skills import CQLambda, LearnerParams, QLambda, ScriptedAdvisor, train, train_shared
from skills.envs import GRID_ID, GridWorldEnv

EPISODES = 100
SEEDS = (0, 1, 2)


def grid():
    return GridWorldEnv(max_steps=1000)


LEVEL = 0.9 * grid().optimal_return(LearnerParams().gamma)


def episodes_to_90(run):
    return run.episodes_to(LEVEL) or EPISODES + 1


def mean_episodes(make_run):
    return float(np.mean([episodes_to_90(make_run(seed)) for seed in SEEDS]))


def test_gymnasium_contract():
    env = gym.make(GRID_ID)
    check_env(env.unwrapped)
    obs, info = env.reset(seed=3)
    assert obs == 5 * 11 and info == {"success": False}
    assert env.unwrapped.shortest_steps() == 18


def test_rewards_and_walls():
    env = GridWorldEnv(3, start=(0, 0), target=(0, 2), obstacles=[(0, 1)])
    env.reset()
    assert env.step(1)[1] == -1.0 and env.cell == (0, 0)      # west: off the grid, stays
    assert env.step(3)[1] == -1.0 and env.cell == (0, 0)      # east: into the obstacle, stays
    assert env.step(0)[1:3] == (0.0, False)                    # north: a free cell
    env.step(3), env.step(3)
    state, reward, terminated, truncated, info = env.step(2)   # south onto the target
    assert (reward, terminated, info["success"]) == (1.0, True, True)
    assert env.optimal_actions()[env.index((1, 0))] == 3 and env.shortest_steps() == 4


def test_bad_grid_is_named():
    with pytest.raises(SkillError, match="target"):
        GridWorldEnv(5, target=(9, 9))
    with pytest.raises(SkillError, match="cannot be reached"):
        GridWorldEnv(3, start=(0, 0), target=(2, 2), obstacles=[(0, 1), (1, 0), (1, 1)])
    with pytest.raises(SkillError, match="action"):
        GridWorldEnv().step(4)


def advised(quality):
    def make_run(seed):
        env = grid()
        advisor = ScriptedAdvisor(quality, env.optimal_actions(), 4, seed=seed)
        return train(CQLambda(121, 4, seed=seed), env, EPISODES, advisor=advisor, seed=seed, eval_steps=100,
                     until=LEVEL)
    return make_run


@functools.lru_cache(maxsize=None)
def alone(seed):
    return train(QLambda(121, 4, seed=seed), grid(), EPISODES, seed=seed, eval_steps=100, until=LEVEL)


def test_good_advice_needs_fewer_episodes_and_wrong_advice_still_converges():
    q = mean_episodes(alone)
    good = mean_episodes(advised("optimal"))
    assert good < q / 2
    runs = [advised("wrong")(seed) for seed in SEEDS]
    assert all(run.episodes_to(LEVEL) is not None for run in runs)          # it still converges
    assert all(run.advice_requests > 0 for run in runs)


def test_silent_advisor_leaves_it_autonomous():
    env = grid()
    run = train(CQLambda(121, 4, seed=0), env, 5, advisor=ScriptedAdvisor("silent", env.optimal_actions(), 4),
                seed=0, eval_steps=100)
    assert run.advice_requests > 0 and run.unanswered == run.advice_requests
    assert all(r.advised == 0 for r in run.results)


def test_sharing_with_two_peers_converges_sooner_than_alone():
    def shared(seed):
        learners = [QLambda(121, 4, seed=10 * seed + i) for i in range(3)]
        return train_shared(learners, [grid() for _ in learners], EPISODES, seed=seed, eval_steps=100,
                            until=LEVEL)
    assert mean_episodes(shared) < mean_episodes(alone)


def test_the_same_seed_gives_the_same_curve():
    def curve(seed):
        env = grid()
        advisor = ScriptedAdvisor("noisy", env.optimal_actions(), 4, seed=seed)
        return train(CQLambda(121, 4, seed=seed), env, 8, advisor=advisor, seed=seed, eval_steps=100).curve
    assert curve(5) == curve(5)
    assert curve(5) != curve(6) or curve(6) != curve(7)
