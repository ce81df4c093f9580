"""The shipped shape classifier: a multi-class SVM (pairwise, as in the paper) over the
chosen shape features, with a confidence per prediction.

The model file holds no pickled code: it is a NumPy ``.npz`` of the training features (only
the chosen columns, float32), their labels and a JSON header (format and version, the
classes and the scene they came from, the feature names, the kernel and its parameters,
the confidence threshold). Loading fits the SVM again on those samples (deterministic,
well under a second for a few thousand samples), so a file is small, safe to open and
readable by any scikit-learn version. A file that is not such a model raises
``ClassifierModelError`` naming it and ``knowplan train-classifier``.
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from sklearn.calibration import CalibratedClassifierCV
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC

from core.detections import UNKNOWN_CLASS
from core.errors import ClassifierModelError, UnknownClassesError
from perception.shape_features import FEATURE_NAMES

FORMAT = "knowplan-shape-classifier"
FORMAT_VERSION = 1
#: the shipped model (``knowplan train-classifier`` writes it)
DEFAULT_MODEL = Path(__file__).parent / "data" / "shape_classifier.npz"
UNKNOWN = UNKNOWN_CLASS
RETRAIN = "re-train it with `knowplan train-classifier`"


@dataclass(frozen=True)
class Prediction:
    """The most likely class and its probability; ``cls`` is ``UNKNOWN`` below the threshold."""

    cls: str
    confidence: float
    best: str           # the most likely class even when it is not trusted


@dataclass
class ShapeClassifier:
    """An SVM over ``features`` (names from ``perception.shape_features.FEATURE_NAMES``)."""

    classes: tuple[str, ...]
    features: tuple[str, ...]
    kernel: dict                      # SVC parameters: kernel, C, degree / gamma
    samples: np.ndarray               # (n, len(features)) training features
    labels: np.ndarray                # (n,) indices into classes
    threshold: float = 0.6
    info: dict = field(default_factory=dict)   # scene, seed, cross-validation figures, ...

    def __post_init__(self):
        self.samples = np.asarray(self.samples, np.float32)
        self.labels = np.asarray(self.labels, int)
        self._columns = [FEATURE_NAMES.index(name) for name in self.features]
        # Platt-scaled probabilities from 3-fold cross-validated decision values, then one SVM
        # on all samples (scikit-learn's successor of SVC(probability=True))
        svm = make_pipeline(StandardScaler(), SVC(**dict(self.kernel)))
        self._svm = CalibratedClassifierCV(svm, method="sigmoid", cv=3, ensemble=False)
        self._svm.fit(self.samples.astype(float), self.labels)

    # ---------------------------------------------------------------- use
    def columns(self, vectors: np.ndarray) -> np.ndarray:
        """The chosen columns of full feature vectors (n, len(FEATURE_NAMES))."""
        return np.atleast_2d(np.asarray(vectors, float))[:, self._columns]

    def predict(self, vectors: np.ndarray, *, threshold: float | None = None) -> list[Prediction]:
        """One prediction per full feature vector; below ``threshold`` (default the model's) unknown."""
        threshold = self.threshold if threshold is None else float(threshold)
        vectors = np.atleast_2d(np.asarray(vectors, float))
        if len(vectors) == 0:
            return []
        probabilities = self._svm.predict_proba(self.columns(vectors))
        known = self._svm.classes_
        out = []
        for row in probabilities:
            best = int(np.argmax(row))
            cls = self.classes[int(known[best])]
            confidence = float(row[best])
            out.append(Prediction(cls if confidence >= threshold else UNKNOWN, round(confidence, 4), cls))
        return out

    def check_classes(self, classes, *, scene: str = "scene") -> None:
        """Refuse a scene whose item classes this model was not trained on (listing them)."""
        unknown = sorted(set(classes) - set(self.classes))
        if unknown:
            raise UnknownClassesError(f"{scene}: item classes {', '.join(unknown)} are unknown to the shape "
                                      f"classifier (trained on {', '.join(self.classes)}); {RETRAIN} on this scene")

    # ---------------------------------------------------------------- file
    def header(self) -> dict:
        return {"format": FORMAT, "version": FORMAT_VERSION, "classes": list(self.classes),
                "features": list(self.features), "kernel": self.kernel, "threshold": self.threshold,
                "info": self.info}

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("wb") as handle:
            np.savez_compressed(handle, samples=self.samples, labels=self.labels.astype(np.int16),
                                header=np.array(json.dumps(self.header(), sort_keys=True)))
        return path


#: models loaded, by (file, modification time, size): loading fits the SVM and its Platt
#: calibration again (about 2 s for 12 classes), and every Engine with detector="svm" loads one
_LOADED: dict[tuple, ShapeClassifier] = {}


def load_classifier(path: str | Path | None = None) -> ShapeClassifier:
    """The model in ``path`` (default: the shipped one). ``ClassifierModelError`` names a file
    that is missing, unreadable or foreign. A file loaded before and not changed since gives
    the same (read-only) model again."""
    path = Path(DEFAULT_MODEL if path is None else path)
    if not path.is_file():
        raise ClassifierModelError(f"classifier model {path}: no such file; {RETRAIN}")
    stat = path.stat()
    key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size)
    if key not in _LOADED:
        _LOADED[key] = _read(path)
    return _LOADED[key]


def _read(path: Path) -> ShapeClassifier:
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {key: data[key] for key in ("samples", "labels", "header")}
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError) as error:
        raise ClassifierModelError(f"classifier model {path}: not a knowplan shape-classifier model "
                                   f"({type(error).__name__}: {error}); {RETRAIN}") from None
    try:
        header = json.loads(str(arrays["header"]))
    except json.JSONDecodeError as error:
        raise ClassifierModelError(f"classifier model {path}: unreadable header ({error}); {RETRAIN}") from None
    return _from_header(path, header, arrays)


def _from_header(path: Path, header, arrays) -> ShapeClassifier:
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        found = header.get("format") if isinstance(header, dict) else header
        raise ClassifierModelError(f"classifier model {path}: not a knowplan shape-classifier model "
                                   f"(format {found!r}); {RETRAIN}")
    if header.get("version") != FORMAT_VERSION:
        raise ClassifierModelError(f"classifier model {path}: format version {header.get('version')!r}, this "
                                   f"knowplan reads version {FORMAT_VERSION}; {RETRAIN}")
    unknown = [name for name in header.get("features", []) if name not in FEATURE_NAMES]
    samples, labels = arrays["samples"], arrays["labels"]
    classes = header.get("classes") or []
    if unknown or samples.ndim != 2 or samples.shape[1] != len(header.get("features", [])) \
            or len(labels) != len(samples) or len(classes) < 2 or labels.min() < 0 or labels.max() >= len(classes):
        raise ClassifierModelError(f"classifier model {path}: inconsistent contents (features "
                                   f"{unknown or 'ok'}, samples {samples.shape}, labels {labels.shape}, "
                                   f"{len(classes)} classes); {RETRAIN}")
    return ShapeClassifier(tuple(classes), tuple(header["features"]), dict(header["kernel"]), samples, labels,
                           float(header.get("threshold", 0.6)), dict(header.get("info", {})))
