"""Transfer of the command classifier: leave one labelled set out (issue 31).

The four development sets (``commands.yaml``, set A ``commands_dev_2026-12-25.yaml``, set B
``commands_dev_b_2026-12-25.yaml``, set C ``commands_dev_c_2026-12-25.yaml``, written for transfer
with verbs and nouns of none of the others) in turn: the learned stage (``tab/learned.py``) is
fitted on the others and scored on the one left out, for each variant (the model deciding alone, the hybrid where it
overrides the rules only with at least a probability, the model without the rules' answer and
stages). The rule classifier learns nothing here, so its figure on each set is in-sample:
every set but C was tuned on (``git log -- tab/``); the figure says what the rules reach, not how
they transfer. Set C's figure before the rules were changed for it is its transfer figure
(benchmarks/README.md). Commands the text checks refuse (``CommandError``) count as misses, as in
``benchmarks/commands.py``. The frozen blind set is never read here.

    PYTHONPATH=. .venv/bin/python benchmarks/commands_transfer.py          # table
    PYTHONPATH=. .venv/bin/python benchmarks/commands_transfer.py --json
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

import yaml

from tab import CommandError, classify
from tab.features import features
from tab.learned import decide, fit

HERE = Path(__file__).resolve().parent
SETS = {"commands": HERE / "data" / "commands.yaml", "A": HERE / "data" / "commands_dev_2026-12-25.yaml",
        "B": HERE / "data" / "commands_dev_b_2026-12-25.yaml", "C": HERE / "data" / "commands_dev_c_2026-12-25.yaml"}
RULE_FEATURES = ("rule:", "step:", "last:", "mapped")  # what the rule stages add to Table 3.1's cosines


def rule_results(path: Path) -> list[tuple[object | None, str]]:
    """(rule Classification or None when refused, label) of every command of ``path``."""
    out = []
    for command in yaml.safe_load(path.read_text(encoding="utf-8"))["commands"]:
        try:
            out.append((classify(command["text"], learned=False), command["category"]))
        except CommandError:
            out.append((None, command["category"]))
    return out


def without_rules(vector: dict[str, float]) -> dict[str, float]:
    return {k: v for k, v in vector.items() if not k.startswith(RULE_FEATURES)}


def score(results, model, *, threshold: float | None, strip: bool = False) -> dict:
    """Accuracy overall and per category; ``threshold`` None: the rules alone."""
    total, right = Counter(), Counter()
    for result, label in results:
        total[label] += 1
        if result is None:
            continue
        if threshold is None:
            got = result.category
        elif strip:
            got = model.predict(without_rules(features(result)))[0]
        else:
            got = decide(result, model, override_probability=threshold).category
        right[label] += got == label
    return {"accuracy": round(sum(right.values()) / sum(total.values()), 4),
            "per_category": {c: round(right[c] / n, 4) for c, n in sorted(total.items())}}


def transfer(threshold_list: list[float], c_list: list[float]) -> dict:
    results = {name: rule_results(path) for name, path in SETS.items()}
    vectors = {name: [(features(r), label) for r, label in rs if r is not None] for name, rs in results.items()}
    out: dict = {"rules_in_sample": {name: score(rs, None, threshold=None) for name, rs in results.items()}}
    for held_out in SETS:
        train = [pair for name in SETS if name != held_out for pair in vectors[name]]
        for c in c_list:
            model = fit([v for v, _ in train], [y for _, y in train], C=c)
            stripped = fit([without_rules(v) for v, _ in train], [y for _, y in train], C=c)
            row = out.setdefault(f"C={c}", {}).setdefault(held_out, {})
            for threshold in threshold_list:
                row[f"hybrid>={threshold}"] = score(results[held_out], model, threshold=threshold)
            row["features_only"] = score(results[held_out], stripped, threshold=0.0, strip=True)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--thresholds", type=float, nargs="+", default=[0.0, 0.6, 0.7, 0.8, 0.9])
    parser.add_argument("--C", type=float, nargs="+", default=[0.3, 1.0, 3.0])
    args = parser.parse_args()
    if any(not 0.0 <= t <= 1.0 for t in args.thresholds) or any(c <= 0 for c in args.C):
        parser.error("--thresholds must lie in [0, 1] and --C be positive")
    figures = transfer(args.thresholds, args.C)
    if args.json:
        print(json.dumps(figures))
        return
    print("rules (in-sample: every set was tuned on): " + ", ".join(
        f"{name} {f['accuracy']:.4f}" for name, f in figures["rules_in_sample"].items()))
    for key, rows in figures.items():
        if key == "rules_in_sample":
            continue
        print(f"leave one set out, {key} (trained on the others, scored on the named one):")
        variants = next(iter(rows.values())).keys()
        for variant in variants:
            cells = ", ".join(f"{name} {rows[name][variant]['accuracy']:.4f}" for name in rows)
            mean = sum(rows[name][variant]["accuracy"] for name in rows) / len(rows)
            print(f"  {variant:<14} {cells}   mean {mean:.4f}")


if __name__ == "__main__":
    main()
