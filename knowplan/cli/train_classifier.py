"""``knowplan train-classifier``: render a training set of a scene's classes, choose the
shape features and kernel by cross-validation, write the model file (seed 001).

    knowplan train-classifier [SCENE] [--renders 400] [--seed 0] [--subsets 40] [--out FILE]

Without ``--out`` the shipped model (``perception/classify/data/shape_classifier.npz``)
is replaced. It records the scene's classes, so a scene with other classes is refused
until the classifier is trained on it.
"""

from __future__ import annotations

import argparse
import json

from core.errors import OptionError


def add_train_classifier_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``train-classifier`` on the ``knowplan`` parser's subparsers."""
    train = subparsers.add_parser("train-classifier", help="re-train the shape classifier on a scene's classes")
    train.add_argument("scene", nargs="?", default="grocery")
    train.add_argument("--renders", type=int, default=400,
                       help="training images rendered (default 400: the shipped model)")
    train.add_argument("--seed", type=int, default=0)
    train.add_argument("--subsets", type=int, default=40, help="feature subsets tried by cross-validation")
    train.add_argument("--threshold", type=float, default=None,
                       help="confidence below which a detection is unknown (default: that of the 5 %% least "
                            "confident cross-validated predictions)")
    train.add_argument("--out", help="model file to write (default: the shipped model)")
    train.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    train.set_defaults(handler=run_train_classifier)
    return train


def run_train_classifier(arguments) -> int:
    from perception.classify.model import DEFAULT_MODEL
    from sim.classify_training import train_classifier

    if arguments.renders < 10:
        raise OptionError(f"--renders: expected an integer >= 10, got {arguments.renders}")
    if arguments.subsets < 2:
        raise OptionError(f"--subsets: expected an integer >= 2, got {arguments.subsets}")
    if arguments.threshold is not None and not 0.0 <= arguments.threshold <= 1.0:
        raise OptionError(f"--threshold: expected a number in 0..1, got {arguments.threshold}")
    out = arguments.out or DEFAULT_MODEL
    model = train_classifier(arguments.scene, renders=arguments.renders, seed=arguments.seed,
                             max_subsets=arguments.subsets, out=out, threshold=arguments.threshold)
    print(json.dumps({"model": str(out), "classes": list(model.classes), "features": list(model.features),
                      "kernel": model.kernel, **{k: v for k, v in model.info.items() if k != "class_specs"}}))
    return 0
