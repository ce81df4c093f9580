"""The execution report (``execution_report``), its records' schema (``records``) and its
files (``files``: reading a damaged file, checking where a report or snapshots go)."""

from knowplan.report.execution_report import COMPONENTS, ActionRecord, ExecutionReport, FailureRecord
from knowplan.report.files import ReportWarning

__all__ = ["COMPONENTS", "ActionRecord", "ExecutionReport", "FailureRecord", "ReportWarning"]
