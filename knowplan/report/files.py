"""Reading report files line by line, and checking where a report or snapshots will go.

``read_records`` keeps every intact record of a report file and skips the bad lines (a torn
last line of a killed run, a corrupt line in the middle, a line a person mangled), warning
with their numbers (``ReportWarning``); ``strict=True`` raises ``ReportError`` at the first.
A file that is no report at all (missing, a directory, empty, prose, another JSON document,
binary) is a ``ReportError`` naming the file in either mode.

``check_report_path`` and ``check_snapshot_dir`` fail before a run starts when its report or
snapshots could not be written, instead of after the first action ran.
"""

from __future__ import annotations

import codecs
import json
import os
import tempfile
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from core.errors import ReportError, shown
from knowplan.report.records import BadRecord, parse_record

MAX_LINE_BYTES = 10 * 1024 * 1024  # a longer line is skipped unread (a report line is a few kB)
_SHOWN_LINES = 10  # bad lines named one by one in a warning


class ReportWarning(UserWarning):
    """A report file loaded with some lines skipped (their numbers are in the message)."""


@dataclass
class ReadRecords:
    """What a report file held: its valid records in order, and the lines skipped with why."""

    records: list[tuple[str, dict[str, Any]]] = field(default_factory=list)
    skipped: list[tuple[int, str]] = field(default_factory=list)
    lines: int = 0


def read_records(path: str | os.PathLike, *, strict: bool = False) -> ReadRecords:
    """The valid records of the report file ``path``, bad lines skipped (warned) or, with
    ``strict``, a ``ReportError`` naming the first (once the file is known to be a report:
    a file of prose is "not a report", not "bad line 1"). Blank lines are neither records
    nor bad.

    Raises ``ReportError`` naming the file when it cannot be read or holds no valid record
    at all; an empty file is one too (a run writes its header before anything else).
    """
    path = Path(path)
    result = ReadRecords()
    for number, line in _lines(path):
        result.lines = number
        try:
            if isinstance(line, BadRecord):
                raise line
            if not line.strip():
                continue
            result.records.append(parse_record(_decode_json(line)))
        except BadRecord as error:
            result.skipped.append((number, str(error)))
    if not result.records:
        if not result.skipped:
            raise ReportError(f"report {path}: empty file (no records)")
        number, why = result.skipped[0]
        raise ReportError(f"report {path}: not a knowplan execution report: no valid record in "
                          f"{result.lines} lines (line {number}: {why})")
    if result.skipped and strict:
        number, why = result.skipped[0]
        raise ReportError(f"report {path}: line {number}: {why}")
    if result.skipped:
        warnings.warn(ReportWarning(_skipped_message(path, result)), stacklevel=3)
    return result


def _lines(path: Path):
    """``(number, text)`` for each line of the file, or ``(number, BadRecord)`` for a line that
    is too long or not UTF-8 text; a UTF-8 byte order mark at the start is dropped."""
    try:
        if path.is_dir():
            raise ReportError(f"report {path}: is a directory, not a report file")
        sink = path.open("rb")
    except FileNotFoundError:
        raise ReportError(f"report {path}: no such file") from None
    except ReportError:
        raise
    except (OSError, ValueError) as error:
        raise ReportError(f"report {path}: cannot read it: {_reason(error)}") from None
    with sink:
        number = 0
        while True:
            try:
                raw = sink.readline(MAX_LINE_BYTES + 1)
            except OSError as error:
                raise ReportError(f"report {path}: cannot read it: {_reason(error)}") from None
            if not raw:
                return
            number += 1
            if number == 1 and raw.startswith(codecs.BOM_UTF8):
                raw = raw[len(codecs.BOM_UTF8):]
            if len(raw) > MAX_LINE_BYTES and not raw.endswith(b"\n"):
                while raw and not raw.endswith(b"\n"):  # skip the rest of the line unread
                    raw = sink.readline(1024 * 1024)
                yield number, BadRecord(f"line longer than {MAX_LINE_BYTES} bytes")
                continue
            try:
                yield number, raw.decode("utf-8")
            except UnicodeDecodeError as error:
                yield number, BadRecord(f"not UTF-8 text (byte {error.start}: {raw[error.start:error.start + 1]!r})")


def _decode_json(line: str) -> Any:
    try:
        return json.loads(line)
    except RecursionError:
        raise BadRecord("JSON nested too deeply") from None
    except ValueError as error:  # JSONDecodeError, or an integer of thousands of digits
        raise BadRecord(f"not JSON ({error}): {shown(line.strip())}") from None


def _skipped_message(path: Path, result: ReadRecords) -> str:
    shown_lines = "; ".join(f"line {number}: {why}" for number, why in result.skipped[:_SHOWN_LINES])
    more = len(result.skipped) - _SHOWN_LINES
    return (f"report {path}: skipped {len(result.skipped)} bad line(s) of {result.lines} "
            f"(lines {', '.join(str(n) for n, _ in result.skipped)}): {shown_lines}"
            + (f"; and {more} more" if more > 0 else ""))


# -- where a run writes -------------------------------------------------------------------
def check_report_path(path: str | os.PathLike) -> Path:
    """``path`` as a ``Path`` if a report can be written there; else ``ReportError`` naming it.

    Fails when the path is a directory, an ancestor is a file, the folder is not writable,
    or a write is refused (``/dev/full``). Nothing is left behind: an absent file is created
    and removed again, an existing one is opened for appending and not changed.
    """
    path = Path(path)
    try:
        if path.is_dir():
            raise ReportError(f"report path {path}: is a directory; expected a file path")
        folder = _nearest_existing(path.parent)
        if not folder.is_dir():
            raise ReportError(f"report path {path}: {folder} is a file, not a folder")
        if path.exists() or path.is_symlink():
            _probe(path, os.O_WRONLY | os.O_APPEND | os.O_NONBLOCK)
        elif folder == path.parent:
            _probe(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, remove=True)
        elif not os.access(folder, os.W_OK | os.X_OK):
            raise ReportError(f"report path {path}: cannot create folders in {folder}: permission denied")
    except ReportError:
        raise
    except (OSError, ValueError) as error:  # ValueError: a path with a NUL byte
        raise ReportError(f"report path {path}: cannot write there: {_reason(error)}") from None
    return path


def check_snapshot_dir(path: str | os.PathLike) -> Path:
    """``path`` as a ``Path``, created if absent, if snapshots can be written into it; else
    ``ReportError`` naming it (a file, not creatable, not writable)."""
    path = Path(path)
    try:
        if path.exists() and not path.is_dir():
            raise ReportError(f"snapshots folder {path}: is a file, not a folder")
        folder = _nearest_existing(path)
        if not folder.is_dir():
            raise ReportError(f"snapshots folder {path}: {folder} is a file, not a folder")
        path.mkdir(parents=True, exist_ok=True)
        descriptor, probe = tempfile.mkstemp(prefix=".knowplan-probe-", dir=path)
        try:
            os.write(descriptor, b"\n")
        finally:
            os.close(descriptor)
            os.unlink(probe)
    except ReportError:
        raise
    except (OSError, ValueError) as error:
        raise ReportError(f"snapshots folder {path}: cannot write there: {_reason(error)}") from None
    return path


def _nearest_existing(path: Path) -> Path:
    """``path`` or its nearest ancestor that exists (the current folder for a relative path)."""
    while not (path.exists() or path.is_symlink()) and path != path.parent:
        path = path.parent
    return path


def _probe(path: Path, flags: int, *, remove: bool = False) -> None:
    """Open ``path`` with ``flags`` and write zero bytes: a device that refuses writes
    (``/dev/full``) refuses this too, a regular file is left as it was; ``remove`` deletes
    the file this created."""
    descriptor = os.open(path, flags, 0o644)
    try:
        os.write(descriptor, b"")
    finally:
        os.close(descriptor)
        if remove:
            path.unlink()


def _reason(error: BaseException) -> str:
    return error.strerror if isinstance(error, OSError) and error.strerror else str(error)
