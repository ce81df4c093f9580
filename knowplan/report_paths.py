"""Up-front checks of where a run writes its report and snapshots.

A report path whose parent is a file, that is a directory, or that cannot be opened for
appending, and a snapshot folder that cannot be created or written to, fail before the
world is built (``Engine.__init__``), not after the first action. ``ReportError`` names the
path and what is expected. Nothing is written to the report file (it is opened for append
and closed; a new file is left empty); the snapshot probe file is removed again.
"""

from __future__ import annotations

import os
from pathlib import Path

from kb.errors import ReportError, shown


def check_report_path(path: str | Path) -> Path:
    """``path`` as a Path if a report can be appended there, else ReportError naming it."""
    path = Path(path)
    if path.is_dir():
        raise ReportError(f"report {shown(str(path))}: is a directory; expected a file path (e.g. run.jsonl)")
    ancestor = path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:  # the report creates missing folders
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ReportError(f"report {shown(str(path))}: {shown(str(ancestor))} is a file; "
                          f"expected a file path in a directory")
    if ancestor != path.parent:
        if not os.access(ancestor, os.W_OK | os.X_OK):
            raise ReportError(f"report {shown(str(path))}: folder {shown(str(ancestor))} is not writable; "
                              f"expected a writable file path")
        return path
    existed = path.exists()
    try:
        with open(path, "a", encoding="utf-8"):
            pass
    except OSError as error:
        raise ReportError(f"report {shown(str(path))}: cannot be written ({error.strerror or error}); "
                          f"expected a writable file path") from None
    if not existed and path.is_file() and path.stat().st_size == 0:
        path.unlink()  # the check leaves no file behind; the report creates it
    return path


def check_snapshot_dir(path: str | Path) -> Path:
    """``path`` as a Path of a writable folder (created if missing), else ReportError naming it."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ReportError(f"snapshots {shown(str(path))}: is a file; expected a folder for the PNG snapshots")
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / f".knowplan-probe-{os.getpid()}"
        probe.touch()
        probe.unlink()
    except OSError as error:
        raise ReportError(f"snapshots {shown(str(path))}: cannot be written ({error.strerror or error}); "
                          f"expected a writable folder") from None
    return path
