"""Errors of the Test Action Bank, below the one root ``kb.errors.KnowplanError``.

Bad input (a database file that is missing or is not a TAB, a bad task name or clue, an
illegal tree operation) is kept apart from "not found" (a task or test action that the bank
does not hold), as ``kb.errors`` keeps bad input apart from "no solution".
"""

from __future__ import annotations

from kb.errors import KnowplanError


class TabDatabaseError(KnowplanError, ValueError):
    """The TAB database cannot be used as it is (names the file or URL; ``--init`` recreates it)."""


class TabDatabaseMissing(TabDatabaseError):
    """The TAB database file does not exist."""


class TabDatabaseCorrupt(TabDatabaseError):
    """The file is not an SQLite database, or holds other tables than a TAB's."""


class TabInputError(KnowplanError, ValueError):
    """A task name, clue, category or tree operation is malformed (names the field and value)."""


class TaskNotFound(KnowplanError, LookupError):
    """No task (or test action) of that name or index; lists near candidates when it can."""


class AmbiguousTask(TaskNotFound):
    """A task name found in several trees: give its category or its index."""
