"""Learning a skill with a human in the loop (seed 001): Watkins Q(lambda), CQ(lambda) with
advice, several learners sharing knowledge, Gymnasium environments (the 11x11 grid, the
bag-shaking task in PyBullet) and the learned skill as a policy file the TMI runs.

The learning core (``params``, ``learners``, ``advisors``, ``training``, ``envs.grid``,
``policy``) imports no simulator; ``skills.envs.shake`` and ``skills.shaking`` use ``sim``.
"""

from skills.advisors import Advisor, ConsoleAdvisor, LimitedAdvisor, ScriptedAdvisor, check_advice
from skills.learners import AUTONOMOUS, SEMI_AUTONOMOUS, CQLambda, QLambda, gather
from skills.params import LearnerParams
from skills.training import EpisodeResult, TrainingRun, greedy_return, run_episode, train, train_shared

__all__ = ["AUTONOMOUS", "SEMI_AUTONOMOUS", "Advisor", "ConsoleAdvisor", "CQLambda", "EpisodeResult", "LearnerParams",
           "LimitedAdvisor", "QLambda", "ScriptedAdvisor", "TrainingRun", "check_advice", "gather",
           "greedy_return", "run_episode", "train", "train_shared"]
