"""Every bad input of ``bad_inputs.CASES`` gets a named error (or a correct answer), in a child
process under a time-out, so a hang or a crash fails one case instead of hanging CI."""

from __future__ import annotations

import pytest

from evaluation.robustness.bad_inputs import CASES, Case
from evaluation.robustness.isolated import problem_of, run_cases


@pytest.fixture(scope="module")
def results():
    return run_cases(CASES, jobs=2)


@pytest.mark.parametrize("case", CASES, ids=[case.id for case in CASES])
def test_bad_input(case: Case, results):
    problem = problem_of(case, results[case.id])
    assert problem is None, problem
