"""Learning tasks from demonstrations (seed 003): the Figure 8 curve, execution in new scenes,
seconds per stage.

For each task, 1..N seeded demonstrations by the scripted teacher (evaluation/demos.py:
random objects and poses) are merged one by one; the rules after each demonstration are the
Figure 8 curve, once with every recogniser on (the paper's Discussion) and once with the
paper's recognisers for the task (sections 4.1 and 4.2). Then the stacking task learned
from all N is done in ``--scenes`` new seeded tables with a can and a box of sizes the
demonstrations never used (the "test" split), and the hanging task (Table 3's rules, learned
with the paper's recognisers) in ``--scenes`` new seeded tables with a peg rail and a tag with
a loop (``evaluation.demos.hang_scene``: an item the teacher never hung), each checked by
looking again (``hang_success``).

    .venv/bin/python benchmarks/learning.py [--demos 6] [--scenes 20] [--first-scene 0] [--json] [--plot FILE]

``--first-scene N``: the new scenes are ``stack_scene(seed)`` / ``hang_scene(seed)`` for seed in
``range(N, N + scenes)`` (develop on some seeds, report on others).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from core.errors import KnowplanError  # noqa: E402

from evaluation.demos import hang_scene, hanging_demo, stack_scene, stacking_demo  # noqa: E402
from learn import Demonstration, learn_task, merge, observe  # noqa: E402
from learn.observe import track  # noqa: E402
from perception import (PerceptionParams, Recognisers, cloud_from_view, preprocess, recognise_features,  # noqa: E402
                        recognise_relations, segment)

PAPER = {"stack": Recognisers.named(["surface", "base", "mass_center", "touching", "above", "below"]),
         "hang": Recognisers.named(["hole", "peg", "mass_center", "below", "inside"])}
TABLE_3 = {("object_0", "peg", "inside", "object_1", "hole"), ("object_1", "hole", "below", "object_0", "peg"),
           ("object_1", "mass_center", "below", "object_0", "peg")}
STACK_RULES = {("object_1", "base", "touching", "object_0", "surface"),
               ("object_1", "mass_center", "above", "object_0", "surface")}


def one_view_seconds(views, bounds, params: PerceptionParams) -> float:
    """Pre-processing plus recognition (objects, features, relations) of the first camera view."""
    from perception import clouds_from_views
    points = clouds_from_views(views[:1], bounds=bounds)
    seconds = []
    for _ in range(2):      # the second run: the first also pays scipy's and Open3D's first-call costs
        start = time.perf_counter()
        objects = segment(preprocess(points, params), params)
        recognise_relations(recognise_features(objects, Recognisers.all(), params), Recognisers.all(), params)
        seconds.append(time.perf_counter() - start)
    return seconds[-1]


def converged_at(history) -> int | None:
    """The first number of demonstrations after which the rules no longer change."""
    for n in range(len(history)):
        if all(history[m] == history[-1] for m in range(n, len(history))):
            return n + 1
    return None


def learn_curve(task: str, demos: int, params: PerceptionParams) -> dict:
    tracked, view_s = [], []
    for seed in range(demos):
        views = stacking_demo(seed) if task == "stack" else hanging_demo(seed)
        view_s.append(one_view_seconds(views.before, views.bounds, params))
        demo = Demonstration.from_views(views, name=f"{task} {seed}")
        tracked.append(track(demo.before, demo.after, params, what=demo.name))
    result = {}
    for label, recognisers in (("all", Recognisers.all()), ("paper", PAPER[task])):
        learned = learn_task(task, tracked, recognisers=recognisers, params=params)
        hypotheses = [observe(t, recognisers, params).hypothesis for t in tracked]
        # the shared relations alone, before the minimal reduction (the paper merges only)
        raw = [len(merge(hypotheses[:n], minimal=False)[0]) for n in range(1, len(tracked) + 1)]
        result[label] = {"rules_by_demos": [len(h) for h in learned.history], "rules": learned.history[-1],
                         "shared_by_demos": raw, "converged_at": converged_at(learned.history),
                         "stage_s": learned.seconds}
    # the tracking's pre-processing and object seconds were spent once, reported with "all"
    for stage in ("preprocessing", "objects"):
        result["paper"]["stage_s"][stage] = 0.0
    result["one_view_s"] = float(np.median(view_s))
    return result


def run_stacking(task, scenes: int, first: int = 0) -> dict:
    seeds = range(first, first + scenes)
    return run_task(task, [stack_scene(seed, split="test") for seed in seeds], seeds)


def run_hanging(task, scenes: int, first: int = 0) -> dict:
    seeds = range(first, first + scenes)
    return run_task(task, [hang_scene(seed) for seed in seeds], seeds)


def run_task(task, scenes: list, seeds=None) -> dict:
    """Do ``task`` in each new scene (``seeds``: the scenes' seeds, default their indices);
    success, seconds and one line per run."""
    from knowplan import Engine
    from knowplan.learning import do_task
    from sim.scene.model import scene_from_dict
    outcomes, grounding_s, execution_s, messages = [], [], [], []
    for seed, scene in zip(range(len(scenes)) if seeds is None else seeds, scenes):
        with Engine(scene_from_dict(scene), seed=seed) as engine:
            start = time.perf_counter()
            try:
                report = do_task(engine, task)
            except KnowplanError as error:       # not grounded: a failed scene, said why
                outcomes.append(False)
                messages.append(f"scene {seed}: FAILED {type(error).__name__}: {error}")
                continue
            total = time.perf_counter() - start
        outcomes.append(report.success)
        execution_s.append(sum(a.timings.get(k, 0.0) for a in report.execution.actions for k in a.timings))
        grounding_s.append(total - execution_s[-1])
        messages.append(f"scene {seed}: {'ok' if report.success else 'FAILED'} {report.goal} "
                        f"{report.execution.status} {report.message}")
    return {"success": float(np.mean(outcomes)) if outcomes else None, "scenes": len(scenes),
            "grounding_and_checks_s": float(np.mean(grounding_s)) if grounding_s else None,
            "planning_execution_s": float(np.mean(execution_s)) if execution_s else None, "runs": messages}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--demos", type=int, default=6)
    parser.add_argument("--scenes", type=int, default=20, help="new scenes to do each task in (0: learning only)")
    parser.add_argument("--first-scene", type=int, default=0,
                        help="the new scenes' seeds are FIRST_SCENE .. FIRST_SCENE + SCENES - 1")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--plot", default=None, help="save the Figure 8 curves to this PNG")
    args = parser.parse_args(argv)
    params = PerceptionParams()
    results = {}
    for task in ("stack", "hang"):
        print(f"learning {task} from 1..{args.demos} demonstrations", file=sys.stderr)
        results[task] = learn_curve(task, args.demos, params)
    from learn import LearnedTask, Rule
    stack = LearnedTask("stack", [Rule(*r) for r in results["stack"]["paper"]["rules"]])
    print(f"doing stack in {args.scenes} new scenes from seed {args.first_scene}", file=sys.stderr)
    results["stack"].update(run_stacking(stack, args.scenes, args.first_scene) if args.scenes > 0 else
                            {"success": None, "scenes": 0, "grounding_and_checks_s": None,
                             "planning_execution_s": None, "runs": []})
    results["stack"]["rules_match_paper"] = {tuple(r) for r in results["stack"]["paper"]["rules"]} == STACK_RULES
    results["hang"]["rules_match_table_3"] = {tuple(r) for r in results["hang"]["paper"]["rules"]} == TABLE_3
    hang = LearnedTask("hang", [Rule(*r) for r in results["hang"]["paper"]["rules"]])
    print(f"doing hang in {args.scenes} new scenes from seed {args.first_scene}", file=sys.stderr)
    results["hang"].update(run_hanging(hang, args.scenes, args.first_scene) if args.scenes > 0 and hang.rules else
                           {"success": None, "scenes": 0, "grounding_and_checks_s": None,
                            "planning_execution_s": None, "runs": []})
    results["hang_success"] = results["hang"]["success"]
    results["first_scene"] = args.first_scene
    if args.json:
        print(json.dumps(results, indent=1, default=float))
    else:
        for task in ("stack", "hang"):
            for label in ("all", "paper"):
                r = results[task][label]
                print(f"{task} ({label} recognisers): rules by demonstrations {r['rules_by_demos']} (shared before "
                      f"the reduction {r['shared_by_demos']}), converged at "
                      f"{r['converged_at']}: " + "; ".join(" ".join(rule) for rule in r["rules"]))
            print(f"{task}: one view pre-processing + recognition {results[task]['one_view_s']:.3f} s; stages (s) " +
                  ", ".join(f"{k} {v:.2f}" for k, v in results[task]["all"]["stage_s"].items()))
        for task in ("stack", "hang"):
            s = results[task]
            if s["scenes"]:
                print(f"{task} in new scenes: success {s['success']:.2f} over {s['scenes']} scenes; grounding + "
                      f"checks {s['grounding_and_checks_s']:.1f} s, planning + execution "
                      f"{s['planning_execution_s']:.1f} s per scene")
            for line in s["runs"]:
                print("  " + line)
        print(f"stack rules = the paper's: {results['stack']['rules_match_paper']}; hang rules = Table 3: "
              f"{results['hang']['rules_match_table_3']}")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        figure, axes = plt.subplots(1, 2, figsize=(9, 3.5))
        for axis, task in zip(axes, ("hang", "stack")):
            for label in ("all", "paper"):
                counts = results[task][label]["rules_by_demos"]
                axis.plot(range(1, len(counts) + 1), counts, marker="o", label=f"{label} recognisers")
            axis.set_title(task)
            axis.set_xlabel("demonstrations")
            axis.set_ylabel("rules")
            axis.legend()
        figure.tight_layout()
        figure.savefig(args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
