"""Feature-subset and kernel selection by cross-validation (the paper's section 4).

The paper enumerated every subset of its nine features and, for each, the polynomial
degree and RBF width, with 3-fold cross-validation. Here the features come in groups
(``FEATURE_GROUPS``: each mask feature alone, the cuboid extents, the height, the colour
histogram); the subsets tried are the full set, the paper's best four, every single
group, and seeded random subsets up to ``max_subsets`` in all (a count, not seconds);
then a hill climb from the best of them adds or drops one group at a time while that
raises the score (at most ``climb`` more subsets: random subsets of 15 groups rarely hit
the best, a neighbour of a good one often does). Each is scored with a default RBF SVM;
the best ``refine`` subsets then get a grid search
(``GridSearchCV``) over polynomial (K = (1 + g x.y)^d) and RBF kernels. The winner is the
best mean CV accuracy, ties to the fewer features.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from sklearn.calibration import CalibratedClassifierCV
from sklearn.model_selection import GridSearchCV, StratifiedGroupKFold, StratifiedKFold, cross_val_predict, cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC

from perception.shape_features import FEATURE_GROUPS, FEATURE_NAMES

PAPER_FOUR = ("bbox_ratio", "major_axis", "extent", "roundness")
KERNEL_GRID = [
    {"svc__kernel": ["poly"], "svc__degree": [2, 3, 4], "svc__coef0": [1.0], "svc__C": [1.0, 10.0, 100.0]},
    {"svc__kernel": ["rbf"], "svc__gamma": ["scale", 0.02, 0.1], "svc__C": [1.0, 10.0, 100.0]},
]


@dataclass(frozen=True)
class Selection:
    """The chosen features and kernel, their CV accuracy, and every subset's first score."""

    features: tuple[str, ...]
    kernel: dict
    cv_accuracy: float
    best_poly: float
    best_rbf: float
    tried: tuple[tuple[tuple[str, ...], float], ...]   # (groups, default-RBF CV accuracy)


def candidate_subsets(max_subsets: int, seed: int) -> list[tuple[str, ...]]:
    """Group subsets to try, in a fixed order for ``seed``."""
    groups = list(FEATURE_GROUPS)
    subsets: list[tuple[str, ...]] = [tuple(groups), PAPER_FOUR] + [(g,) for g in groups]
    rng = np.random.default_rng(seed)
    attempts = 0
    while len(subsets) < max_subsets and attempts < 50 * max_subsets:
        attempts += 1
        size = int(rng.integers(2, len(groups)))
        pick = tuple(sorted(rng.choice(len(groups), size, replace=False)))
        subset = tuple(groups[i] for i in pick)
        if subset not in subsets:
            subsets.append(subset)
    return subsets[:max_subsets]


def columns_of(groups: tuple[str, ...]) -> tuple[str, ...]:
    """The feature names of ``groups``, in ``FEATURE_NAMES`` order."""
    chosen = {name for group in groups for name in FEATURE_GROUPS[group]}
    return tuple(name for name in FEATURE_NAMES if name in chosen)


def _pipeline(**svc) -> object:
    return make_pipeline(StandardScaler(), SVC(**svc))


def _climb(score, scored: list, climb: int) -> None:
    """Hill climb from the best of ``scored`` (appending to it): the best one-group change
    (add or drop) while it raises the score, ``climb`` subsets scored at most."""
    seen = {frozenset(groups) for groups, _ in scored}
    best_groups, best_score = max(scored, key=lambda entry: (entry[1], -len(entry[0])))
    budget = climb
    while budget > 0:
        current = set(best_groups)
        neighbours = [current ^ {group} for group in FEATURE_GROUPS]
        neighbours = [n for n in neighbours if n and frozenset(n) not in seen][:budget]
        if not neighbours:
            return
        step = None
        for neighbour in neighbours:
            seen.add(frozenset(neighbour))
            groups = tuple(g for g in FEATURE_GROUPS if g in neighbour)
            entry = (groups, score(groups))
            scored.append(entry)
            if entry[1] > (step[1] if step else best_score):
                step = entry
        budget -= len(neighbours)
        if step is None:
            return
        best_groups, best_score = step


def select_model(vectors: np.ndarray, labels: np.ndarray, *, max_subsets: int = 40, refine: int = 4,
                 folds: int = 3, seed: int = 0, climb: int = 60, images: np.ndarray | None = None) -> Selection:
    """Choose features and kernel for full feature vectors ``vectors`` (n, len(FEATURE_NAMES)).

    ``images``: the image each sample came from; the folds then keep an image's segments
    together (they share its lighting, so split apart they flatter colour features)."""
    vectors, labels = np.asarray(vectors, float), np.asarray(labels, int)
    cv = _folds(labels, images, folds, seed)

    def score(subset) -> float:
        index = [FEATURE_NAMES.index(name) for name in columns_of(subset)]
        return round(float(np.mean(cross_val_score(_pipeline(kernel="rbf", C=10.0), vectors[:, index], labels,
                                                   cv=cv))), 4)

    scored = [(groups, score(groups)) for groups in candidate_subsets(max_subsets, seed)]
    _climb(score, scored, climb)
    ranked = sorted(scored, key=lambda entry: (-entry[1], len(columns_of(entry[0]))))
    best = None
    best_poly = best_rbf = 0.0
    for groups, _ in ranked[:refine]:
        features = columns_of(groups)
        index = [FEATURE_NAMES.index(name) for name in features]
        search = GridSearchCV(_pipeline(), KERNEL_GRID, cv=cv)
        search.fit(vectors[:, index], labels)
        results = search.cv_results_
        for kernel in ("poly", "rbf"):
            mine = [s for s, k in zip(results["mean_test_score"], results["param_svc__kernel"]) if k == kernel]
            if kernel == "poly":
                best_poly = max(best_poly, float(max(mine)))
            else:
                best_rbf = max(best_rbf, float(max(mine)))
        key = (round(float(search.best_score_), 4), -len(features))
        if best is None or key > best[0]:
            params = {k.removeprefix("svc__"): v for k, v in search.best_params_.items()}
            best = (key, features, params)
    (score, _), features, params = best
    return Selection(features, params, score, round(best_poly, 4), round(best_rbf, 4), tuple(scored))


def _folds(labels: np.ndarray, images, folds: int, seed: int) -> list:
    """Stratified folds (train/test index pairs), grouped by image when ``images`` is given."""
    if images is None:
        return list(StratifiedKFold(n_splits=folds, shuffle=True, random_state=seed).split(labels, labels))
    splitter = StratifiedGroupKFold(n_splits=folds, shuffle=True, random_state=seed)
    return list(splitter.split(labels, labels, np.asarray(images)))


def confidence_threshold(samples: np.ndarray, labels: np.ndarray, kernel: dict, *, unknown_share: float = 0.05,
                         folds: int = 3, seed: int = 0) -> float:
    """The confidence below which a detection is reported unknown: the ``unknown_share``
    quantile of the cross-validated predictions' confidences on ``samples`` (already the
    chosen columns), calibrated as the model is (Platt scaling over 3 folds).

    Precision hardly rises with the threshold here (the few confusions are confident ones:
    a can seen half hidden looks like another can), so the threshold is not chosen for a
    precision but to set apart what looks least like anything trained on."""
    cv = StratifiedKFold(n_splits=folds, shuffle=True, random_state=seed)
    model = CalibratedClassifierCV(_pipeline(**kernel), method="sigmoid", cv=3, ensemble=False)
    probabilities = cross_val_predict(model, np.asarray(samples, float), np.asarray(labels, int), cv=cv,
                                      method="predict_proba")
    return float(np.floor(np.quantile(probabilities.max(axis=1), unknown_share) * 100) / 100)
