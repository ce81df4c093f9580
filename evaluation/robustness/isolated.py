"""Run bad-input cases in child processes, so a hang or a crash is a result, not a stuck CI.

Cases of one *group* share a child (``python -m evaluation.robustness.worker GROUP``): it
builds the group's setup once (an Engine, a scratch folder, ...), then runs the cases it is
given one by one and writes one JSON line per case. The parent waits for each line with a
per-case time-out:

- no line in time: the case is a ``hang``; the child is killed, the rest of the group runs
  in a fresh child;
- the child ends without a line: the case is a ``crash`` (exit code kept);
- otherwise the child's verdict: ``named_error`` (a ``KnowplanError`` subclass), ``raw_exception``
  (any other exception), ``ok`` (no error; the case's check passed) or ``wrong_answer``.

CLI cases (group ``cli``) run the ``knowplan`` command itself, one process each.
``benchmarks/robustness.py`` and ``tests/robustness/test_bad_inputs.py`` both run the table this way.
"""

from __future__ import annotations

import json
import os
import selectors
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from evaluation.robustness.bad_inputs import CASES, Case

REPO_ROOT = Path(__file__).resolve().parents[2]
WORKER = "evaluation.robustness.worker"
MAX_MESSAGE_CHARS = 5000  # a sane message: values are cut (core.errors.shown), problems capped
CASE_TIMEOUT_S = 60.0  # a safety net per case (the slowest builds an Engine: ~10 s)
SETUP_TIMEOUT_S = 120.0  # building a group's setup (an Engine) before the first case
SOLO_GROUPS = ("cli", "run")  # each case of these in a process of its own (a run changes the world)


@dataclass
class Result:
    """What one case did: ``outcome`` and, for an error, its type names (MRO) and message."""

    id: str
    outcome: str
    types: list[str] = field(default_factory=list)
    message: str = ""
    stderr_lines: int = 0  # CLI cases: non-usage lines on stderr
    exit_code: int | None = None

    @property
    def type(self) -> str:
        return self.types[0] if self.types else ""


def run_cases(cases: list[Case] = CASES, *, jobs: int = 2, timeout_s: float = CASE_TIMEOUT_S) -> dict[str, Result]:
    """Run every case (groups in parallel over ``jobs`` workers); results by case id."""
    groups: dict[str, list[Case]] = {}
    for case in cases:
        groups.setdefault(case.group, []).append(case)
    batches = [[case] for group in SOLO_GROUPS for case in groups.pop(group, [])] + list(groups.values())
    batches.sort(key=len, reverse=True)  # the long groups first, the CLI cases fill in
    results: dict[str, Result] = {}
    with tempfile.TemporaryDirectory(prefix="kp_robust_") as scratch, ThreadPoolExecutor(jobs) as pool:
        for batch_results in pool.map(lambda batch: _run_batch(batch, Path(scratch), timeout_s), batches):
            results.update({result.id: result for result in batch_results})
    return results


def _run_batch(batch: list[Case], scratch: Path, timeout_s: float) -> list[Result]:
    if batch[0].group == "cli":
        return [_run_cli(batch[0], scratch, timeout_s)]
    results: list[Result] = []
    pending = list(batch)
    while pending:
        results += _run_in_child(pending, scratch, timeout_s)
        done = {result.id for result in results}
        pending = [case for case in pending if case.id not in done]
    return results


def _child_env() -> dict[str, str]:
    """The parent's environment, with this checkout first on the child's path (the child runs
    in a scratch folder, and must import the same code as the parent)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO_ROOT), env.get("PYTHONPATH", "")])
    env["PYTHONHASHSEED"] = "0"
    return env


def _run_in_child(cases: list[Case], scratch: Path, timeout_s: float) -> list[Result]:
    """One child for as many of ``cases`` as it gets through; stops at the first hang or crash."""
    folder = Path(tempfile.mkdtemp(prefix=cases[0].group + "_", dir=scratch))
    child = subprocess.Popen([sys.executable, "-m", WORKER, cases[0].group, str(folder), *[c.id for c in cases]],
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, cwd=folder, env=_child_env(),
                             text=True)
    results: list[Result] = []
    selector = selectors.DefaultSelector()
    selector.register(child.stdout, selectors.EVENT_READ)
    try:
        for index, case in enumerate(cases):
            line = _next_line(child, selector, SETUP_TIMEOUT_S + timeout_s if index == 0 else timeout_s)
            if line is None:
                results.append(Result(case.id, "hang", message=f"no answer within {timeout_s:.0f} s"))
                break
            if line == "":
                child.wait(timeout=10)
                results.append(Result(case.id, "crash", message="the process ended without an answer",
                                      exit_code=child.returncode))
                break
            results.append(Result(**json.loads(line)))
    finally:
        selector.close()
        if child.poll() is None:
            child.kill()
        child.wait()
    return results


def _next_line(child: subprocess.Popen, selector: selectors.BaseSelector, timeout_s: float) -> str | None:
    """The child's next output line; "" at end of output; None after ``timeout_s`` of silence."""
    if not selector.select(timeout_s):
        return None
    return child.stdout.readline()


def _run_cli(case: Case, scratch: Path, timeout_s: float) -> Result:
    """``knowplan ARGS``: must exit 2 with one line ``knowplan: Error: message`` (no traceback)."""
    folder = Path(tempfile.mkdtemp(prefix="cli_", dir=scratch))
    from evaluation.robustness.worker import prepare_files  # the same scratch files as the Python cases

    argv = [arg.format(**prepare_files(folder)) for arg in case.argv]
    try:
        done = subprocess.run([sys.executable, "-m", "knowplan.cli", *argv], capture_output=True, text=True,
                              cwd=folder, env=_child_env(), timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return Result(case.id, "hang", message=f"no exit within {timeout_s:.0f} s")
    lines = [line for line in done.stderr.splitlines() if line.strip() and not _usage_line(line)]
    text = "\n".join(lines)
    if "Traceback" in done.stderr:
        outcome = "raw_exception"
    elif done.returncode < 0:
        outcome = "crash"
    elif done.returncode == 2 and lines:
        outcome = "named_error"
    else:
        outcome = "wrong_answer"
    error_type = lines[-1].split(":")[1].strip() if lines and lines[-1].count(":") >= 2 else ""
    return Result(case.id, outcome, types=[error_type] if error_type else [], message=text,
                  stderr_lines=len(lines), exit_code=done.returncode)


def _usage_line(line: str) -> bool:
    """argparse's usage block (``usage: ...`` and its indented continuation lines)."""
    return line.startswith("usage:") or line.startswith(" ")


def problem_of(case: Case, result: Result) -> str | None:
    """Why ``result`` is not what ``case`` expects, or None when it is."""
    if case.expect == "ok":
        return None if result.outcome == "ok" else f"{result.outcome}: {result.message[:2000]}"
    if result.outcome != "named_error":
        return f"{result.outcome} {result.type}: {result.message[:2000]}"
    if case.group == "cli":
        if result.stderr_lines != 1:
            return f"expected one stderr line, got:\n{result.message}"
        if case.expect != "usage" and result.type != case.expect:
            return f"expected {case.expect}, got: {result.message}"
    elif case.expect not in result.types:
        return f"expected {case.expect}, got {result.type}: {result.message[:500]}"
    if case.contains.lower() not in result.message.lower():
        return f"{case.contains!r} not in: {result.message[:1000]}"
    if len(result.message) > MAX_MESSAGE_CHARS:
        return f"message of {len(result.message)} chars"
    return None
