"""The bag-shaking task in PyBullet: reward from perception, 0 for a still policy, positive
for a good one, the same seed the same episode, and learning with a scripted human."""

import numpy as np
import pybullet as p
import pytest
from gymnasium.utils.env_checker import check_env

from core.errors import SkillError
from skills import CQLambda, LearnerParams, ScriptedAdvisor, greedy_return, train
from skills.envs.shake import ShakeEnv
from skills.shake_params import STATE_NAMES, ShakeParams, action_of, expert_actions


@pytest.fixture(scope="module")
def env():
    env = ShakeEnv()
    yield env
    env.close()


def rollout(env, actions, seed):
    env.reset(seed=seed)
    rewards, info = [], {}
    for action in actions:
        _, reward, terminated, truncated, info = env.step(action)
        rewards.append(reward)
        if terminated or truncated:
            break
    return rewards, info


def good_policy():
    return [action_of(STATE_NAMES.index("X1+"), "fast"), action_of(0, "fast")] * 4


def test_still_policy_earns_nothing(env):
    rewards, info = rollout(env, [action_of(0, "slow")] * 3, seed=0)
    assert rewards == [0.0, 0.0, 0.0] and info["cubes_out"] == 0 and not info["success"]


def test_good_policy_empties_the_container_and_is_reproducible(env):
    rewards, info = rollout(env, good_policy(), seed=4)
    assert sum(rewards) > 0 and info["success"] and info["cubes_out"] == 5
    assert info["moves"] <= 4 and info["sim_time_s"] < 2.0
    again, _ = rollout(env, good_policy(), seed=4)
    assert again == rewards                          # same seed, same episode, bit for bit


def test_slow_moves_keep_the_cubes_in(env):
    slow = [action_of(STATE_NAMES.index("X1+"), "slow"), action_of(0, "slow")] * 2
    rewards, info = rollout(env, slow, seed=0)
    assert info["cubes_out"] == 0 and sum(rewards) == 0.0


def test_counting_is_by_the_camera(env):
    """A cube put on the table is seen and counted; one on the floor beside it is not."""
    env.reset(seed=0)
    assert env.count_out() == 0
    p.resetBasePositionAndOrientation(env.cubes[0], [0.65, 0.1, 0.74], [0, 0, 0, 1], physicsClientId=env.client)
    p.resetBasePositionAndOrientation(env.cubes[1], [0.9, 0.1, 0.02], [0, 0, 0, 1], physicsClientId=env.client)
    assert env.count_out() == 1


def test_gymnasium_contract_and_bad_input(env):
    check_env(env, skip_render_check=True)
    with pytest.raises(SkillError, match="action"):
        env.step(38)
    with pytest.raises(SkillError, match="tilt_deg|unknown shake parameters"):
        ShakeParams.from_mapping({"tilt": 90})
    with pytest.raises(SkillError, match="cubes"):
        ShakeParams(cubes=0)


def test_cq_with_a_scripted_human_learns_to_shake(env):
    params = LearnerParams(epsilon=0.1)
    learner = CQLambda(19, 38, params, seed=0)
    advisor = ScriptedAdvisor("optimal", expert_actions(), 38, seed=0)
    run = train(learner, env, 2, advisor=advisor, seed=0, eval_steps=8)
    assert run.advice_requests > 0 and run.results[0].rewarded
    assert greedy_return(learner, env, seed=11, max_steps=8) > 0
    _, info = rollout(env, [learner.best_action(0), learner.best_action(STATE_NAMES.index("X1+"))], seed=12)
    assert info["success"]
