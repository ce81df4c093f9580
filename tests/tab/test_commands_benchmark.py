"""``benchmarks/commands.py``'s second sets (issue 31): the development and frozen sets are
reported by their figures; only the development set's misses are kept for printing."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _benchmark():
    spec = importlib.util.spec_from_file_location("commands_benchmark", ROOT / "benchmarks" / "commands.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_second_set_gives_figures_per_category_and_kind(tmp_path):
    path = tmp_path / "set.yaml"
    path.write_text('commands:\n'
                    '  - {text: "Hand me the towel.", category: pass, kind: plain}\n'
                    '  - {text: "Remind me to call my sister.", category: unclassified, kind: distractor}\n'
                    '  - {text: "Please sing me a song.", category: pass, kind: plain}\n', encoding="utf-8")
    figures = _benchmark().second_set(path)
    assert figures["commands"] == 3 and figures["file"] == "set.yaml"
    assert figures["per_category"] == {"pass": 0.5, "unclassified": 1.0}
    assert figures["per_kind"] == {"distractor": 1.0, "plain": 0.5}
    assert [m[0] for m in figures["misses"]] == ["Please sing me a song."]


def test_the_dev_set_is_in_the_repository_beside_the_frozen_one():
    module = _benchmark()
    assert module.DEV.is_file() and module.FROZEN.is_file() and module.DEV != module.FROZEN
    assert len(module.load_commands(module.DEV)) >= 150
