"""The learned final stage of the command classifier (tab/features.py, tab/learned.py, issue 31).

The phrasings here are in no labelled set (commands.yaml, sets A and B): the stage must carry
to sentences nobody trained or tuned on. The model file is the shipped one, read as shipped;
a retrain gives it back byte for byte (seeded, deterministic), and a foreign file is refused.
"""

from __future__ import annotations

import json

import pytest

from core.errors import CommandModelError, KnowplanError
from tab import classify
from tab.features import FEATURE_SET, features
from tab.learned import CommandModel, decide, load_model, model_path, retrain, shipped_model


@pytest.mark.parametrize(("text", "category"), [
    ("Would you mind handing me the stapler?", "pass"),
    ("Please shift the armchair into the corner.", "move"),
    ("Help me drink my lemonade, my hands are weak.", "feed"),
    ("Could you help me climb onto the sofa?", "support"),
    ("What's the weather like tomorrow?", "unclassified"),
])
def test_unseen_phrasings(text, category):
    result = classify(text)
    assert result.category == category, result.reason
    assert any(step.startswith("learned:") for step in result.steps), result.steps
    assert "top features:" in result.reason


def test_features_are_general():
    vector = features(classify("Would you mind handing me the stapler?", learned=False))
    assert "rule:pass" in vector and "speaker" in vector and "question" in vector
    # no content word of the command is a feature's name
    assert not any(word in name for name in vector for word in ("stapler", "hand", "mind"))


def _model(weight_on: str, toward: str) -> CommandModel:
    """A real two-feature model that sends ``weight_on`` to ``toward`` (no fitting needed)."""
    classes = ("move", "pass", "unclassified")
    weights = tuple((4.0, 0.0) if cls == toward else (0.0, 0.0) for cls in classes)
    return CommandModel(classes, (weight_on, "unused"), weights, (0.0, 0.0, 0.0))


def test_override_is_a_named_step_and_respects_the_threshold():
    rules = classify("pass me the salt", learned=False)
    assert rules.category == "pass"
    taken = decide(rules, _model("rule:pass", "move"), override_probability=0.5)
    assert taken.category == "move" and taken.verb == "move"
    assert taken.steps[-1].startswith("learned: move p=") and "over the rules' pass" in taken.steps[-1]
    assert "rule:pass" in taken.steps[-1]
    kept = decide(rules, _model("rule:pass", "move"), override_probability=0.99)
    assert kept.category == "pass" and "the rules' pass kept" in kept.steps[-1]


def test_retrain_is_deterministic_and_gives_the_shipped_model(tmp_path):
    out = tmp_path / "model.json"
    retrain(out=out)
    assert out.read_bytes() == model_path().read_bytes()
    assert load_model(out) == shipped_model()


@pytest.mark.parametrize(("content", "named"), [
    ("not json at all", "not JSON"),
    (json.dumps({"format": "sklearn-pickle", "version": 1}), "expected format 'knowplan-command-model'"),
    (json.dumps({"format": "knowplan-command-model", "version": 1, "feature_set": "other-features-9"}),
     "made for feature set 'other-features-9'"),
    (json.dumps({"format": "knowplan-command-model", "version": 1, "feature_set": FEATURE_SET,
                 "classes": ["pass", "move"], "features": ["a", "b"], "weights": [[1.0]], "intercepts": [0, 0]}),
     "expected 2 weight rows of 2"),
])
def test_foreign_model_file_refused(tmp_path, content, named):
    path = tmp_path / "model.json"
    path.write_text(content, encoding="utf-8")
    with pytest.raises(CommandModelError, match=named) as caught:
        load_model(path)
    assert isinstance(caught.value, KnowplanError) and str(path) in str(caught.value)


def test_missing_model_file_refused(tmp_path):
    with pytest.raises(CommandModelError, match="cannot be read"):
        load_model(tmp_path / "absent.json")


def _transfer_benchmark():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "benchmarks" / "commands_transfer.py"
    spec = importlib.util.spec_from_file_location("commands_transfer", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_transfer_scores_rules_model_and_refusals(tmp_path):
    bench = _transfer_benchmark()
    path = tmp_path / "set.yaml"
    path.write_text('commands:\n'
                    '  - {text: "Hand me the towel.", category: pass}\n'
                    '  - {text: "Put the towel away; now.", category: move}\n', encoding="utf-8")
    results = bench.rule_results(path)
    assert results[1][0] is None  # a semicolon is refused (CommandError) and counts as a miss
    assert bench.score(results, None, threshold=None) == {"accuracy": 0.5, "per_category": {"move": 0.0, "pass": 1.0}}
    sends_to_move = _model("rule:pass", "move")
    assert bench.score(results, sends_to_move, threshold=0.5)["accuracy"] == 0.0
    vector = features(results[0][0])
    assert "rule:pass" in vector and not any(k.startswith(bench.RULE_FEATURES) for k in bench.without_rules(vector))


def test_transfer_refuses_options_it_cannot_measure():
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    done = subprocess.run([sys.executable, str(root / "benchmarks" / "commands_transfer.py"), "--thresholds", "1.5"],
                          cwd=root, env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"}, capture_output=True,
                          text=True)
    assert done.returncode == 2 and "--thresholds must lie in [0, 1]" in done.stderr
