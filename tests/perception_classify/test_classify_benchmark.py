"""The classification benchmark refuses options it cannot measure with one line naming the
option, before anything is rendered (``--renders 0`` crashed in a reshape)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from core.paths import REPO_ROOT


@pytest.mark.parametrize(("options", "message"), [
    (["--renders", "0"], "--renders: expected at least 1 held-out render, got 0"),
    (["--episodes", "-1"], "--episodes: expected 0 or more, got -1"),
    (["--detectors", "svm,groundtruth"], "--detectors: unknown groundtruth; expected a comma-separated list of svm, oracle"),
])
def test_a_bad_option_is_one_line_naming_it(options, message):
    run = subprocess.run([sys.executable, str(REPO_ROOT / "benchmarks" / "classify.py"), *options],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert message in run.stderr and "Traceback" not in run.stderr
