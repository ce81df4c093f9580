"""The classification benchmark's fulfillment episodes go through the episode runner
(issue 30: one runner for every episode benchmark): named ``detector:seed`` in its JSON Lines
file, so a run resumed from that file runs only what is missing."""

from __future__ import annotations

import json
import subprocess
import sys

from core.paths import REPO_ROOT


def _classify(*options) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(REPO_ROOT / "benchmarks" / "classify.py"), "--renders", "1",
                           "--json", *options], capture_output=True, text=True, timeout=900)


def test_episodes_stream_into_the_runner_file_and_a_resume_runs_none_again(tmp_path):
    out = tmp_path / "classify.jsonl"
    run = _classify("--episodes", "1", "--first-episode", "0", "--detectors", "oracle", "--out", str(out))
    assert run.returncode == 0, run.stderr[-2000:]
    summary = json.loads(run.stdout)
    assert summary["fulfillment_svm_success"] is None
    [episode] = summary["fulfillment_episodes"]["oracle"]
    assert episode["seed"] == 0 and episode["success"] is True and summary["fulfillment_oracle_success"] == 1.0
    [record] = [json.loads(line) for line in out.read_text().splitlines() if line.strip()]
    assert record["key"] == "oracle:0" and record["row"]["detector"] == "oracle"
    again = _classify("--episodes", "1", "--first-episode", "0", "--detectors", "oracle", "--resume", str(out))
    assert again.returncode == 0, again.stderr[-2000:]
    assert json.loads(again.stdout)["fulfillment_episodes"]["oracle"] == [episode]
    assert len(out.read_text().splitlines()) == 1  # nothing ran twice
