"""Honest outcomes: the requested goal decides the exit code, restocking the
idle robot does afterwards is reported apart, and a run an error ends still ends its
report with a summary record naming the error."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from core.errors import DomainError
from knowplan.cli import main
from knowplan.report import ExecutionReport

RESTOCK_FAILS = Path(__file__).parent / "scenes" / "restock_fails.yaml"
ORDER = "(on coffee_can_1 counter_1)"
RESTOCK = "(on soda_can_1 display_1)"


def _records(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def test_plan_exits_0_when_the_order_is_delivered_though_the_restock_after_it_fails(tmp_path, capsys):
    report_path = tmp_path / "run.jsonl"
    assert main(["plan", str(RESTOCK_FAILS), ORDER, "--report", str(report_path)]) == 0

    summary = _records(report_path)[-1]
    assert summary["type"] == "summary"
    assert summary["success"] is True and summary["status"] == "SUCCESS"
    assert summary["requested"]["achieved"] == [ORDER] and summary["requested"]["not_achieved"] == []
    assert summary["extra"]["status"] == "FAILED" and summary["extra"]["achieved"] == []
    [restock] = summary["extra"]["not_achieved"]
    assert restock["formula"] == RESTOCK and restock["status"] == "GAVE_UP"
    assert "soda_can_1 not found at counter_1, display_1, storage_1" in restock["reason"]

    goals = {g["formula"]: g for g in ExecutionReport.load(report_path).goals}
    assert goals[ORDER]["requested"] and goals[ORDER]["status"] == "ACHIEVED"
    assert not goals[RESTOCK]["requested"] and goals[RESTOCK]["kind"] == "replenish"
    printed = capsys.readouterr().out.splitlines()
    assert "status: SUCCESS" in printed
    assert "restocking (not requested): FAILED - 0 of 1 goals achieved" in printed


def test_an_error_mid_run_still_ends_the_report_with_a_summary_naming_it(engine_factory, tmp_path):
    """A second customer orders a coffee can while the only one is on its way to the
    first: ``order`` raises DomainError from inside the run (an action hook, as the demo's
    customer is); the report keeps the action done and ends with an ABORTED summary."""
    report_path = tmp_path / "run.jsonl"
    engine = engine_factory(RESTOCK_FAILS, report_path=report_path)
    engine.order("CoffeeCan", to="counter_1")
    engine.action_hooks.append(lambda record: engine.order("CoffeeCan", to="counter_1"))
    with pytest.raises(DomainError, match="No CoffeeCan available"):
        engine.run()

    records = _records(report_path)
    assert [r["type"] for r in records] == ["header", "action", "goal", "summary"]
    summary = records[-1]
    assert summary["success"] is False and summary["status"] == "ABORTED"
    assert summary["message"].startswith("DomainError: No CoffeeCan available")
    assert records[2]["formula"] == ORDER and records[2]["status"] == "ABORTED" and records[2]["requested"]
    assert summary["requested"]["not_achieved"][0]["formula"] == ORDER
    assert engine.report.status == "ABORTED" and engine.report.message == summary["message"]
    assert ExecutionReport.load(report_path).status == "ABORTED"


def test_cli_prints_one_line_and_exits_2_on_an_error_mid_run_and_the_report_names_it(tmp_path, capsys):
    """The scene declares no cameras, so the first ``--snapshots`` PNG (the overview
    camera) fails with SceneError after the first action has run."""
    report_path = tmp_path / "run.jsonl"
    argv = ["plan", str(RESTOCK_FAILS), ORDER, "--report", str(report_path), "--snapshots", str(tmp_path / "png")]
    assert main(argv) == 2
    assert capsys.readouterr().err.splitlines() == [
        "knowplan: SceneError: Unknown camera 'overview'; known: robot, "]
    records = _records(report_path)
    assert [r["type"] for r in records] == ["header", "action", "goal", "summary"]
    assert records[-1]["status"] == "ABORTED" and not records[-1]["success"]
    assert records[-1]["message"] == "SceneError: Unknown camera 'overview'; known: robot, "
