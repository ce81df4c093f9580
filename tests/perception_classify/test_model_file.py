"""The classifier's model file: the shipped one loads and knows the grocery classes; a
missing, foreign or corrupt file and a scene of other classes are named errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from core.errors import ClassifierModelError, UnknownClassesError
from perception.classify.model import DEFAULT_MODEL, UNKNOWN, ShapeClassifier, load_classifier
from perception.shape_features import FEATURE_NAMES
from sim.classify_training import class_specs
from sim.scene import load_scene


def small_model(threshold=0.6) -> ShapeClassifier:
    """Two well-apart classes on two features (a model file's round trip needs no renders)."""
    rng = np.random.default_rng(0)
    samples = np.vstack([rng.normal(0.0, 0.1, (20, 2)), rng.normal(3.0, 0.1, (20, 2))])
    return ShapeClassifier(("Ball", "Brick"), ("area", "extent"), {"kernel": "rbf", "C": 10.0}, samples,
                           np.repeat([0, 1], 20), threshold)


def full_vector(**values) -> np.ndarray:
    vector = np.zeros(len(FEATURE_NAMES))
    for name, value in values.items():
        vector[FEATURE_NAMES.index(name)] = value
    return vector


def test_a_saved_model_loads_and_predicts_the_same(tmp_path):
    model = small_model()
    loaded = load_classifier(model.save(tmp_path / "m.npz"))
    assert loaded.classes == model.classes and loaded.features == model.features
    vectors = np.array([full_vector(area=0.0, extent=0.0), full_vector(area=3.0, extent=3.0)])
    assert [p.cls for p in loaded.predict(vectors)] == ["Ball", "Brick"]


def test_a_file_loaded_again_unchanged_is_the_same_model_and_a_rewritten_one_is_read_again(tmp_path):
    import os

    path = small_model(threshold=0.6).save(tmp_path / "m.npz")
    first = load_classifier(path)
    assert load_classifier(path) is first
    small_model(threshold=0.75).save(path)
    os.utime(path, ns=(first_ns := path.stat().st_mtime_ns + 10**9, first_ns))   # a later write
    again = load_classifier(path)
    assert again is not first and again.threshold == 0.75


def test_a_prediction_below_the_threshold_is_unknown_never_guessed():
    model = small_model()
    between = full_vector(area=1.5, extent=1.5)        # as far from one class as from the other
    prediction = model.predict(between[None], threshold=0.9)[0]
    assert prediction.cls == UNKNOWN and prediction.confidence < 0.9 and prediction.best in model.classes


def test_the_shipped_model_knows_the_grocery_classes_and_is_small():
    model = load_classifier()
    scene = load_scene("grocery")
    model.check_classes({item.cls for item in scene.items})
    assert set(model.classes) == {spec.cls for spec in class_specs(scene)}
    assert DEFAULT_MODEL.stat().st_size < 400_000
    assert set(model.features) <= set(FEATURE_NAMES) and model.kernel["kernel"] in ("poly", "rbf")


def test_a_scene_with_classes_the_model_does_not_know_is_refused_naming_them():
    with pytest.raises(UnknownClassesError, match=r"Teapot, Umbrella.*train-classifier"):
        small_model().check_classes({"Ball", "Teapot", "Umbrella"}, scene="scene odd.yaml")


def test_a_missing_model_file_names_it_and_train_classifier(tmp_path):
    with pytest.raises(ClassifierModelError, match=r"nope\.npz: no such file.*knowplan train-classifier"):
        load_classifier(tmp_path / "nope.npz")


@pytest.mark.parametrize("content", [b"", b"not a zip at all", b"PK\x03\x04broken"])
def test_an_unreadable_model_file_names_it_and_train_classifier(tmp_path, content):
    path = tmp_path / "model.npz"
    path.write_bytes(content)
    with pytest.raises(ClassifierModelError, match=r"model\.npz: .*knowplan train-classifier"):
        load_classifier(path)


def test_a_foreign_npz_is_refused(tmp_path):
    path = tmp_path / "weights.npz"
    np.savez(path, samples=np.zeros((3, 2)), labels=np.zeros(3), header=np.array(json.dumps({"format": "other"})))
    with pytest.raises(ClassifierModelError, match=r"weights\.npz: not a knowplan shape-classifier model"):
        load_classifier(path)
    np.savez(path, something=np.zeros(3))
    with pytest.raises(ClassifierModelError, match=r"weights\.npz: not a knowplan shape-classifier model"):
        load_classifier(path)


def test_a_model_of_another_format_version_or_inconsistent_contents_is_refused(tmp_path):
    model = small_model()
    header = model.header()
    path = tmp_path / "m.npz"
    np.savez(path, samples=model.samples, labels=model.labels, header=np.array(json.dumps({**header, "version": 99})))
    with pytest.raises(ClassifierModelError, match="format version 99"):
        load_classifier(path)
    np.savez(path, samples=model.samples[:, :1], labels=model.labels, header=np.array(json.dumps(header)))
    with pytest.raises(ClassifierModelError, match="inconsistent contents"):
        load_classifier(path)
