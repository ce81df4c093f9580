"""Learning tasks from demonstrations (seed 003): clouds -> scene graphs -> task rules -> goals.

Public API::

    task = learn_task("stack", [Demonstration(before, after), ...], min_support=None)
    task.rules, task.history, task.explain()
    task.save("stack.json"); load("stack.json")
    remember(kb, task); learned_tasks(kb)        # the KB lists learned tasks by query
"""

from learn.learned import LearnedTask, load
from learn.learner import DEFAULT_RECOGNISERS, Demonstration, Observation, learn_task, observe
from learn.scene import SceneGraph, describe
from learn.task import MOVED, REFERENCE, Hypothesis, Rule, hypothesis, merge

__all__ = ["DEFAULT_RECOGNISERS", "Demonstration", "Hypothesis", "LearnedTask", "MOVED", "Observation", "REFERENCE",
           "Rule", "SceneGraph", "describe", "hypothesis", "learn_task", "load", "merge", "observe"]

from learn.store import learned_tasks, recall, remember  # noqa: E402

__all__ += ["learned_tasks", "recall", "remember"]
