"""Learning a task from demonstrations: clouds -> scene graphs -> hypothesis -> merged rules.

``learn_task(name, demonstrations)`` runs the paper's Algorithm 1 on each demonstration and
merges as it goes; ``LearnedTask.history`` holds the rules after each demonstration (the
paper's Figure 8 curve), ``on_demo`` reports them as they come (the CLI prints them).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from learn.learned import LearnedTask
from learn.observe import Tracked, track
from learn.scene import SceneGraph, describe
from learn.task import Hypothesis, hypothesis, merge
from perception import PerceptionParams, Recognisers, clouds_from_views

#: every recogniser on (the paper's Discussion); the paper's experiments switched the ones
#: irrelevant to a task off (sections 4.1, 4.2): pass ``Recognisers.named([...])``
DEFAULT_RECOGNISERS = Recognisers.all()


@dataclass(frozen=True)
class Demonstration:
    """The before and after clouds of one demonstration (world points, metres)."""

    before: np.ndarray
    after: np.ndarray
    name: str = "demonstration"

    @staticmethod
    def from_views(views, *, name: str = "demonstration") -> "Demonstration":
        """From an object with ``before`` / ``after`` depth images and the workspace ``bounds``."""
        return Demonstration(clouds_from_views(views.before, bounds=views.bounds),
                             clouds_from_views(views.after, bounds=views.bounds), name)


@dataclass
class Observation:
    """One demonstration understood: both scene graphs, what moved, its hypothesis, stage seconds."""

    before: SceneGraph
    after: SceneGraph
    moved: list[str]
    hypothesis: Hypothesis
    seconds: dict = field(default_factory=dict)


def observe(demo: "Demonstration | Tracked", recognisers: Recognisers = DEFAULT_RECOGNISERS,
            params: PerceptionParams = PerceptionParams()) -> Observation:
    """Algorithm 1 on one demonstration; a ``Tracked`` one (objects already found before and
    after) skips the pre-processing, so several recogniser choices can share it."""
    tracked = demo if isinstance(demo, Tracked) else track(demo.before, demo.after, params, what=demo.name)
    what = getattr(demo, "name", "demonstration")
    before = describe(tracked.before, recognisers, params)
    after = describe(tracked.after, recognisers, params)
    start = time.perf_counter()
    guess = hypothesis(before, after, tracked.moved, what=what)
    seconds = dict(tracked.seconds)
    seconds["features"] = before.seconds["features"] + after.seconds["features"]
    seconds["relations"] = before.seconds["relations"] + after.seconds["relations"]
    seconds["reasoning"] = time.perf_counter() - start
    return Observation(before, after, tracked.moved, guess, seconds)


def learn_task(name: str, demonstrations, *, min_support: int | None = None,
               recognisers: Recognisers = DEFAULT_RECOGNISERS, params: PerceptionParams = PerceptionParams(),
               on_demo: Callable[[int, LearnedTask, Observation], None] | None = None) -> LearnedTask:
    """Merge the hypotheses of ``demonstrations`` (``Demonstration`` or ``Tracked`` each) into
    ``name``'s rules."""
    hypotheses, history, seconds, scenes = [], [], {}, []
    task = LearnedTask(name, [], min_support=min_support, recognisers=list(recognisers.features + recognisers.relations))
    for index, demo in enumerate(demonstrations):
        observation = observe(demo, recognisers, params)
        start = time.perf_counter()
        hypotheses.append(observation.hypothesis)
        rules, counts = merge(hypotheses, min_support)
        observation.seconds["reasoning"] += time.perf_counter() - start
        for stage, value in observation.seconds.items():
            seconds[stage] = seconds.get(stage, 0.0) + value
        history.append([r.as_row() for r in rules])
        scenes.append({"demonstration": getattr(demo, "name", f"demonstration {index + 1}"),
                       "moved": list(observation.moved), "before": observation.before.to_json(),
                       "after": observation.after.to_json()})
        why = "; ".join(h.why for h in hypotheses if h.why and not rules)
        task = LearnedTask(name, rules, demonstrations=index + 1, min_support=min_support, history=list(history),
                           support={" ".join(r.as_row()): n for r, n in sorted(counts.items())},
                           recognisers=task.recognisers, why=why, seconds=dict(seconds), scenes=list(scenes))
        if on_demo is not None:
            on_demo(index + 1, task, observation)
    return task
