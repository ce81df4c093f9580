"""Every bad input of ``bad_inputs.CASES`` gets a named error (or a correct answer), in a child
process under a time-out, so a hang or a crash fails one case instead of hanging CI."""

from __future__ import annotations

import pytest

from bad_inputs import CASES, Case
from isolated import run_cases

MAX_MESSAGE_CHARS = 5000  # a sane message: values are cut (kb.errors.shown), problems capped


@pytest.fixture(scope="module")
def results():
    return run_cases(CASES, jobs=2)


@pytest.mark.parametrize("case", CASES, ids=[case.id for case in CASES])
def test_bad_input(case: Case, results):
    result = results[case.id]
    if case.expect == "ok":
        assert result.outcome == "ok", f"{result.outcome}: {result.message}"
        return
    assert result.outcome == "named_error", f"{result.outcome} {result.type}: {result.message[:2000]}"
    if case.group == "cli":
        assert result.stderr_lines == 1, f"expected one stderr line, got:\n{result.message}"
        if case.expect != "usage":
            assert result.type == case.expect, result.message
    else:
        assert case.expect in result.types, f"expected {case.expect}, got {result.type}: {result.message[:500]}"
    assert case.contains.lower() in result.message.lower(), f"{case.contains!r} not in: {result.message[:1000]}"
    assert len(result.message) <= MAX_MESSAGE_CHARS, f"message of {len(result.message)} chars"
