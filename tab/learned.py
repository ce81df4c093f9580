"""The learned final stage of the command classifier (issue 31).

After the thesis's Table 3.1 stage and the rule stages after it (``tab/classify.py``), a
multinomial logistic regression over the general linguistic features of ``tab/features.py``
(the rules' answer and cosine scores, the stages that fired, the verb's and the object's
WordNet lexicographer files and hypernyms, closed-class cues) gives each category a
probability. Where it disagrees with the rules with at least ``override_probability``
(``tab/data/learned.yaml``) its category is taken; either way its decision is the named step
``learned`` of ``reason``, with the features that weighed most.

The model is a small JSON file (``tab/data/command_model.json``: classes, feature names,
weights, the feature set's name, what it was trained on), read without scikit-learn;
scikit-learn fits it (seeded lbfgs, deterministic):

    PYTHONPATH=. .venv/bin/python -m tab.learned --retrain

A file that is not such a model, or one made for another feature set, raises
``CommandModelError`` naming the file and what was expected.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from core.errors import CommandModelError
from tab.features import FEATURE_SET, features
from tab.lexicon import DATA_DIR, load_data

MODEL_FORMAT = "knowplan-command-model"
MODEL_VERSION = 1
REPO = DATA_DIR.parent.parent


@dataclass(frozen=True)
class CommandModel:
    """Weights of the logistic regression, one row a class."""

    classes: tuple[str, ...]
    names: tuple[str, ...]
    weights: tuple[tuple[float, ...], ...]
    intercepts: tuple[float, ...]
    trained_on: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "_index", {name: i for i, name in enumerate(self.names)})

    def scores(self, vector: dict[str, float]) -> dict[str, float]:
        index = self._index  # type: ignore[attr-defined]
        known = [(index[name], value) for name, value in vector.items() if name in index]
        return {cls: self.intercepts[k] + sum(self.weights[k][i] * v for i, v in known)
                for k, cls in enumerate(self.classes)}

    def probabilities(self, vector: dict[str, float]) -> dict[str, float]:
        """Softmax of the linear scores: category -> probability."""
        scores = self.scores(vector)
        top = max(scores.values())
        exp = {cls: math.exp(s - top) for cls, s in scores.items()}
        total = sum(exp.values())
        return {cls: e / total for cls, e in exp.items()}

    def predict(self, vector: dict[str, float]) -> tuple[str, float]:
        probs = self.probabilities(vector)
        best = max(self.classes, key=lambda c: (probs[c], -self.classes.index(c)))
        return best, probs[best]

    def top_features(self, vector: dict[str, float], category: str, count: int = 3) -> list[tuple[str, float]]:
        """The features that raise ``category`` most over the mean of the other classes."""
        k, index = self.classes.index(category), self._index  # type: ignore[attr-defined]
        others = [j for j in range(len(self.classes)) if j != k]
        weighed = []
        for name, value in vector.items():
            if name in index:
                i = index[name]
                mean = sum(self.weights[j][i] for j in others) / max(1, len(others))
                weighed.append((name, (self.weights[k][i] - mean) * value))
        return sorted(weighed, key=lambda item: (-item[1], item[0]))[:count]

    def to_json(self) -> dict:
        return {"format": MODEL_FORMAT, "version": MODEL_VERSION, "feature_set": FEATURE_SET,
                "classes": list(self.classes), "features": list(self.names),
                "weights": [[round(w, 6) for w in row] for row in self.weights],
                "intercepts": [round(b, 6) for b in self.intercepts], "trained_on": list(self.trained_on)}


@lru_cache(maxsize=1)
def stage_params() -> dict:
    return load_data("learned.yaml")["model"]


def model_path() -> Path:
    return DATA_DIR / str(stage_params()["file"])


def load_model(path: Path | None = None) -> CommandModel:
    """The model of ``path`` (default ``tab/data/command_model.json``); ``CommandModelError`` when
    the file is missing, not JSON, or not a command model of this feature set."""
    path = Path(path) if path is not None else model_path()
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise CommandModelError(f"command model {path}: cannot be read ({exc}); write it with "
                                f"`python -m tab.learned --retrain`") from exc
    except ValueError as exc:
        raise CommandModelError(f"command model {path}: not JSON ({exc})") from exc
    if not isinstance(data, dict) or data.get("format") != MODEL_FORMAT or data.get("version") != MODEL_VERSION:
        got = (data.get("format"), data.get("version")) if isinstance(data, dict) else type(data).__name__
        raise CommandModelError(f"command model {path}: expected format {MODEL_FORMAT!r} version {MODEL_VERSION}, "
                                f"got {got}")
    if data.get("feature_set") != FEATURE_SET:
        raise CommandModelError(f"command model {path}: made for feature set {data.get('feature_set')!r}, "
                                f"expected {FEATURE_SET!r}; retrain it")
    try:
        classes, names = tuple(map(str, data["classes"])), tuple(map(str, data["features"]))
        weights = tuple(tuple(float(w) for w in row) for row in data["weights"])
        intercepts = tuple(float(b) for b in data["intercepts"])
    except (KeyError, TypeError, ValueError) as exc:
        raise CommandModelError(f"command model {path}: missing or malformed field ({exc})") from exc
    if len(classes) < 2 or len(weights) != len(classes) or len(intercepts) != len(classes) \
            or any(len(row) != len(names) for row in weights):
        raise CommandModelError(f"command model {path}: expected {len(classes)} weight rows of {len(names)} "
                                f"and {len(classes)} intercepts")
    return CommandModel(classes, names, weights, intercepts, tuple(map(str, data.get("trained_on", ()))))


@lru_cache(maxsize=1)
def shipped_model() -> CommandModel:
    return load_model()


def decide(result, model: CommandModel | None = None, *, override_probability: float | None = None):
    """The rule ``Classification`` with the learned stage's decision: its category when the model
    disagrees with at least ``override_probability``, and the named step ``learned`` either way."""
    from dataclasses import replace

    from tab.lexicon import verb_table

    model = model or shipped_model()
    threshold = float(stage_params()["override_probability"] if override_probability is None
                      else override_probability)
    vector = features(result)
    category, probability = model.predict(vector)
    top = ", ".join(f"{name} {weight:+.2f}" for name, weight in model.top_features(vector, category))
    before = result.steps or ((result.reason,) if result.reason else ())  # a reason without named steps
    if category == result.category or probability < threshold:
        step = (f"learned: {category} p={probability:.2f}, the rules' {result.category} kept"
                if category != result.category else f"learned: {category} p={probability:.2f} agrees")
        steps = (*before, f"{step} (top features: {top})")
        return replace(result, steps=steps, reason="; ".join(steps))
    step = (f"learned: {category} p={probability:.2f} over the rules' {result.category} "
            f"(top features: {top})")
    steps = (*before, step)
    keyword = verb_table().categories.get(category)
    return replace(result, category=category, verb=keyword, steps=steps, reason="; ".join(steps),
                   ambiguous_between=())


def fit(vectors: list[dict[str, float]], labels: list[str], *, C: float | None = None,
        trained_on: tuple[str, ...] = ()) -> CommandModel:
    """A logistic regression fitted to ``vectors`` (``tab.features.features``) and their categories."""
    import numpy as np
    from sklearn.linear_model import LogisticRegression

    params = stage_params()
    if len(vectors) != len(labels) or len(set(labels)) < 2:
        raise CommandModelError(f"training needs one label a vector and two classes at least, got "
                                f"{len(vectors)} vectors, {len(labels)} labels, classes {sorted(set(labels))}")
    names = tuple(sorted({name for vector in vectors for name in vector}))
    index = {name: i for i, name in enumerate(names)}
    matrix = np.zeros((len(vectors), len(names)))
    for row, vector in enumerate(vectors):
        for name, value in vector.items():
            matrix[row, index[name]] = value
    model = LogisticRegression(C=float(C if C is not None else params["C"]), max_iter=int(params["max_iter"]),
                               random_state=int(params["seed"]))
    model.fit(matrix, labels)
    return CommandModel(tuple(map(str, model.classes_)), names, tuple(tuple(map(float, row)) for row in model.coef_),
                        tuple(map(float, model.intercept_)), trained_on)


def labelled(paths: list[Path]) -> tuple[list[dict[str, float]], list[str]]:
    """The feature vectors of the rule classifier on the labelled sets, and their labels
    (a command the rules refuse with ``CommandError`` is left out: the refusal stays)."""
    import yaml

    from tab.classify import CommandError, classify

    vectors, labels = [], []
    for path in paths:
        for command in yaml.safe_load(Path(path).read_text(encoding="utf-8"))["commands"]:
            try:
                vectors.append(features(classify(command["text"], learned=False)))
            except CommandError:
                continue
            labels.append(command["category"])
    return vectors, labels


def retrain(paths: list[Path] | None = None, out: Path | None = None) -> CommandModel:
    """Fit on the training sets of ``tab/data/learned.yaml`` and write the model file."""
    paths = paths or [REPO / p for p in stage_params()["training"]]
    model = fit(*labelled(paths), trained_on=tuple(Path(p).name for p in paths))
    target = Path(out) if out is not None else model_path()
    target.write_text(json.dumps(model.to_json(), indent=None, sort_keys=True) + "\n", encoding="utf-8")
    shipped_model.cache_clear()
    return model


def main() -> None:
    parser = argparse.ArgumentParser(description="the learned command stage: retrain the shipped model")
    parser.add_argument("--retrain", action="store_true", help="fit on the training sets and write the model")
    parser.add_argument("--out", type=Path, default=None, help="where to write (default tab/data/command_model.json)")
    args = parser.parse_args()
    if not args.retrain:
        parser.error("nothing to do: pass --retrain")
    model = retrain(out=args.out)
    print(f"wrote {args.out or model_path()}: {len(model.classes)} classes, {len(model.names)} features, "
          f"trained on {', '.join(model.trained_on)}")


if __name__ == "__main__":
    main()
