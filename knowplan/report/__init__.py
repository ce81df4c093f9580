"""The execution report (``execution_report``), its action and failure records
(``action_records``), their schema in a file (``records``) and its files (``files``: reading a
damaged file, checking where a report or snapshots go)."""

from knowplan.report.execution_report import COMPONENTS, ActionRecord, ExecutionReport, FailureRecord
from knowplan.report.files import ReportWarning, check_report_path, check_snapshot_dir

__all__ = ["COMPONENTS", "ActionRecord", "ExecutionReport", "FailureRecord", "ReportWarning", "check_report_path",
           "check_snapshot_dir"]
