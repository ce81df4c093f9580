"""Bad inputs: the table of ``evaluation/robustness/bad_inputs.py``, and big scenes.

Runs every case in child processes under time-outs (``evaluation/robustness/isolated.py``) and
counts the outcomes: ``named_error`` (a ``KnowplanError`` subclass, or the CLI's one line),
``ok`` (a legitimate input answered correctly), ``raw_exception``, ``hang``, ``crash`` and
``wrong_answer``; ``as_expected`` counts the cases whose error type and message fragment are
the expected ones. Then times ``load_scene`` on generated scenes of 1,000 and 10,000 items.

    .venv/bin/python benchmarks/robustness.py [--jobs 2] [--json] [--no-cases]
"""

from __future__ import annotations

import argparse
import collections
import json
import tempfile
import time
from pathlib import Path

import yaml

from evaluation.robustness.bad_inputs import CASES
from evaluation.robustness.isolated import problem_of, run_cases
from sim.generate.big import many_item_scene
from sim.scene import load_scene

OUTCOMES = ("named_error", "ok", "raw_exception", "hang", "crash", "wrong_answer")
SCENE_SIZES = (1_000, 10_000)


def case_figures(jobs: int) -> dict:
    started = time.perf_counter()
    results = run_cases(CASES, jobs=jobs)
    counts = collections.Counter(result.outcome for result in results.values())
    problems = {case.id: problem_of(case, results[case.id]) for case in CASES}
    failed = {case_id: problem[:200] for case_id, problem in problems.items() if problem}
    return {"cases": len(CASES), **{name: counts.get(name, 0) for name in OUTCOMES},
            "as_expected": len(CASES) - len(failed), "not_as_expected": failed,
            "wall_s": round(time.perf_counter() - started, 1)}


def load_times() -> dict:
    """Seconds to read, validate and check a generated scene file of N items."""
    figures = {}
    with tempfile.TemporaryDirectory() as folder:
        for count in SCENE_SIZES:
            path = Path(folder) / f"items_{count}.yaml"
            path.write_text(yaml.safe_dump(many_item_scene(count)))
            started = time.perf_counter()
            scene = load_scene(path)
            figures[f"load_s_{count}_items"] = round(time.perf_counter() - started, 2)
            assert len(scene.items) == count, (len(scene.items), count)
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--no-cases", action="store_true", help="only the scene load times")
    arguments = parser.parse_args()
    figures = {} if arguments.no_cases else case_figures(arguments.jobs)
    figures.update(load_times())
    if arguments.json:
        print(json.dumps(figures))
        return
    for name, value in figures.items():
        if name == "not_as_expected":
            for case_id, problem in value.items():
                print(f"  not as expected: {case_id}: {problem}")
        else:
            print(f"{name}: {value}")


if __name__ == "__main__":
    main()
