"""Shape classification (seed 001): held-out accuracy and fulfillment with the SVM detector.

Held-out images are rendered from seeds the shipped model was not trained on (training
uses seed 0; here ``--seed``, default 1000): new arrangements, poses, lighting, noise and
occluders. Accuracy is the paper's classification rate (the most likely class, right or
wrong); ``unknown_share`` is the share the detector would report as unknown at the model's
confidence threshold, ``confident_accuracy`` the accuracy of the rest. Then the
fulfillment benchmark's episodes (same seeds, same targets, same faults) run with
``detector="svm"`` and with ``detector="oracle"``.

    .venv/bin/python benchmarks/classify.py [--renders 60] [--episodes 10] [--first-episode 0]
        [--detectors svm,oracle] [--json] [--plot FILE] [--ray auto|HOST:PORT] [--out FILE]

The episodes go through the episode runner (``knowplan.episodes``): serially by default,
on Ray with ``--ray``; each is named ``detector:seed`` in an ``--out`` / ``--resume`` file.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from evaluation.fulfillment import fulfillment_episode
from knowplan.episodes import add_runner_arguments, main_of, report_crashed, run_episodes, runner_options
from perception.classify.model import UNKNOWN, load_classifier
from sim import load_scene
from sim.classify_training import class_specs, labelled_samples


DETECTORS = ("svm", "oracle")  # whose fulfillment the benchmark compares


def held_out(model, renders: int, seed: int) -> dict:
    specs = class_specs(load_scene(model.info.get("scene", "grocery")))
    vectors, labels = labelled_samples(renders, specs, seed=seed)
    truth = [specs[i].cls for i in labels]
    ranked = model.predict(vectors, threshold=0.0)
    gated = model.predict(vectors)
    classes = list(model.classes)
    confusion = np.zeros((len(classes), len(classes)), int)
    for t, p in zip(truth, ranked):
        confusion[classes.index(t), classes.index(p.cls)] += 1
    per_class = {c: round(float(confusion[i, i] / confusion[i].sum()), 4) if confusion[i].sum() else None
                 for i, c in enumerate(classes)}
    confident = [(t, p.cls) for t, p in zip(truth, gated) if p.cls != UNKNOWN]
    return {"samples": len(truth), "accuracy": round(float(np.mean([t == p.cls for t, p in zip(truth, ranked)])), 4),
            "per_class": per_class, "classes": classes, "confusion": confusion.tolist(),
            "unknown_share": round(1.0 - len(confident) / max(1, len(truth)), 4),
            "confident_accuracy": round(float(np.mean([t == p for t, p in confident])), 4) if confident else None}


def pca_explained(model, components: int = 4) -> float:
    """Share of the variance of the model's (standardised) chosen features that the first
    ``components`` principal components explain (the paper: 4 components, 99.3 %)."""
    samples = np.asarray(model.samples, float)
    scaled = (samples - samples.mean(axis=0)) / np.maximum(samples.std(axis=0), 1e-12)
    values = np.sort(np.linalg.eigvalsh(np.cov(scaled, rowvar=False)))[::-1]
    return round(float(values[:components].sum() / values.sum()), 4)


def fulfillment(episodes: int, first_seed: int, detectors: list[str], **runner) -> dict[str, dict]:
    """The fulfillment episodes of seeds ``first_seed`` .. with each detector, through the
    episode runner (``runner``: ``ray``, ``out``, ``resume``, ... of ``run_episodes``); an
    episode is named ``detector:seed``. A crashed episode counts as a failure."""
    tasks = [{"episode": f"{detector}:{seed}", "seed": seed, "detector": detector}
             for detector in detectors for seed in range(first_seed, first_seed + episodes)]
    run = run_episodes(fulfillment_episode, tasks, key="episode", desc="episodes", **runner)
    report_crashed(run, "episode")
    runs = {}
    for detector in detectors:
        results = [{"seed": row["seed"], "target": row["target"], "success": row["success"], "status": row["status"],
                    "wall_s": round(row["wall_s"], 1)} for row in run.rows if row["detector"] == detector]
        runs[detector] = {"success": sum(r["success"] for r in results) / max(1, episodes), "episodes": results}
    return runs


def plot(confusion, classes, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axis = plt.subplots(figsize=(7, 6))
    axis.imshow(np.asarray(confusion), cmap="Blues")
    axis.set_xticks(range(len(classes)), classes, rotation=60, ha="right", fontsize=8)
    axis.set_yticks(range(len(classes)), classes, fontsize=8)
    for (i, j), value in np.ndenumerate(np.asarray(confusion)):
        if value:
            axis.text(j, i, str(value), ha="center", va="center", fontsize=7)
    axis.set_xlabel("predicted")
    axis.set_ylabel("true")
    axis.set_title("Shape classifier on held-out renders")
    figure.tight_layout()
    figure.savefig(path)


def _check(parser: argparse.ArgumentParser, arguments: argparse.Namespace) -> None:
    """Refuse what cannot be measured before anything is rendered (one line, exit 2)."""
    if arguments.renders < 1:
        parser.error(f"--renders: expected at least 1 held-out render, got {arguments.renders}")
    if arguments.episodes < 0:
        parser.error(f"--episodes: expected 0 or more, got {arguments.episodes}")
    unknown = sorted(set(arguments.detectors.split(",")) - set(DETECTORS))
    if unknown:
        parser.error(f"--detectors: unknown {', '.join(unknown)}; expected a comma-separated list of "
                     f"{', '.join(DETECTORS)}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--renders", type=int, default=60, help="held-out images")
    parser.add_argument("--seed", type=int, default=1000, help="seed of the held-out renders")
    parser.add_argument("--episodes", type=int, default=10, help="fulfillment episodes per detector (0: none)")
    parser.add_argument("--first-episode", type=int, default=0)
    parser.add_argument("--detectors", default="svm,oracle",
                        help="the detectors whose fulfillment runs (comma-separated; a figure not run is null)")
    parser.add_argument("--model", help="model file (default the shipped one)")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--plot", help="save the confusion matrix as an image")
    add_runner_arguments(parser)
    arguments = parser.parse_args(argv)
    _check(parser, arguments)

    model = load_classifier(arguments.model)
    summary = held_out(model, arguments.renders, arguments.seed)
    summary.update(features=list(model.features), kernel=model.kernel, threshold=model.threshold,
                   pca_4_explained=pca_explained(model),
                   training={k: v for k, v in model.info.items() if k != "class_specs"})
    if arguments.episodes > 0:
        runs = fulfillment(arguments.episodes, arguments.first_episode,
                           [detector for detector in DETECTORS if detector in arguments.detectors.split(",")],
                           **runner_options(arguments))
        summary.update(fulfillment_svm_success=runs["svm"]["success"] if "svm" in runs else None,
                       fulfillment_oracle_success=runs["oracle"]["success"] if "oracle" in runs else None,
                       fulfillment_episodes={detector: run["episodes"] for detector, run in runs.items()})
    if arguments.plot:
        plot(summary["confusion"], summary["classes"], arguments.plot)
    if arguments.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(f"held-out samples    {summary['samples']} ({arguments.renders} renders, seed {arguments.seed})")
    print(f"accuracy            {summary['accuracy']:.4f}")
    print(f"unknown share       {summary['unknown_share']:.4f} (confident accuracy {summary['confident_accuracy']})")
    for cls, value in summary["per_class"].items():
        print(f"  {cls:<14} {value}")
    print(f"features            {', '.join(summary['features'])}")
    print(f"kernel              {summary['kernel']} (unknown below confidence {summary['threshold']})")
    print(f"PCA, 4 components   {summary['pca_4_explained']:.4f} of the chosen features' variance")
    if arguments.episodes > 0:
        for detector in DETECTORS:
            figure = summary[f"fulfillment_{detector}_success"]
            if figure is not None:
                print(f"fulfillment {detector:<7} {figure:.2f} ({arguments.episodes} episodes)")
    return 0


if __name__ == "__main__":
    sys.exit(main_of(main))
