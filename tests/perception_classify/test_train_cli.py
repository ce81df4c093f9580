"""``knowplan train-classifier``: bad options are one line and exit 2; a small run writes a
model file of the scene's classes that loads again (ten renders: the shipped model's
training is a benchmark-sized run, not a test)."""

from __future__ import annotations

import json

from pathlib import Path

import pytest

import numpy as np

from core.errors import ClassifierTrainingError, UnknownClassesError
from knowplan.cli.main import main
from knowplan.engine import Engine
from perception.classify.model import load_classifier
from sim.classify_training import MIN_SAMPLES_PER_CLASS, check_samples, class_specs
from sim.scene import load_scene

SCENE = Path(__file__).parent / "scenes" / "two_classes.yaml"


def test_bad_options_are_one_line_naming_them(capsys):
    assert main(["train-classifier", "--renders", "3"]) == 2
    assert capsys.readouterr().err.strip() == "knowplan: OptionError: --renders: expected an integer >= 10, got 3"
    assert main(["train-classifier", "--threshold", "1.5"]) == 2
    assert "--threshold: expected a number in 0..1, got 1.5" in capsys.readouterr().err


def test_an_unknown_scene_is_a_named_error(capsys):
    assert main(["train-classifier", "no_such_store", "--renders", "10"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("knowplan: SceneError") and "no_such_store" in err and err.count("\n") == 1


def test_too_few_samples_of_a_class_is_a_named_error():
    specs = class_specs(load_scene("grocery"))
    labels = np.repeat(np.arange(len(specs)), MIN_SAMPLES_PER_CLASS)
    check_samples(labels, specs, scene="grocery", renders=300)
    with pytest.raises(ClassifierTrainingError, match=r"scene grocery: too few samples of CerealBox \(3\); "
                                                      r"expected at least 9 .*--renders, now 10"):
        check_samples(np.concatenate([labels[labels != 0], [0, 0, 0]]), specs, scene="grocery", renders=10)


def test_a_small_run_writes_a_model_of_the_scene_classes_that_refuses_other_scenes(tmp_path, capsys):
    out = tmp_path / "small.npz"
    assert main(["train-classifier", str(SCENE), "--renders", "10", "--subsets", "2", "--out", str(out)]) == 0
    printed = json.loads(capsys.readouterr().out)
    model = load_classifier(out)
    assert printed["model"] == str(out) and model.classes == ("CerealBox", "CoffeeCan")
    assert model.info["scene"] == "two_classes" and model.info["renders"] == 10 and 0.0 < model.threshold <= 1.0
    with pytest.raises(UnknownClassesError, match=r"scene grocery: item classes ChipsTube, CookieBox, .*WaterBottle "
                                                  r"are unknown to the shape classifier.*train-classifier"):
        Engine("grocery", detector="svm", classifier=out)


def test_the_run_commands_take_the_detector_and_refuse_a_bad_one_in_one_line(capsys):
    assert main(["plan", "grocery", "(on coffee_can_1 counter_1)", "--detector", "yolo"]) == 2
    assert capsys.readouterr().err.strip() == ("knowplan: OptionError: detector: unknown 'yolo'; "
                                               "expected one of oracle, svm")
    # the svm detector with a model of other classes: the scene's classes are named, one line
    assert main(["plan", str(SCENE.parent / "two_classes.yaml"), "(on coffee_can_1 counter_1)",
                 "--detector", "svm", "--classifier", str(Path(__file__).parents[2] / "no_model.npz")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("knowplan: ClassifierModelError") and "no_model.npz" in err and err.count("\n") == 1
