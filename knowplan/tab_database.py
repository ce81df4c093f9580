"""Where the Test Action Bank's database lives, for the library and the CLI alike.

``Engine.command`` opens the default bank when none is given and ``knowplan tab`` / ``knowplan
say`` open the one ``--db`` names: both find it by the same rule, kept here so that the library
does not import its command line. The rule: the given location (a path or a SQLAlchemy URL),
else ``$KNOWPLAN_TAB_DB``, else ``$XDG_DATA_HOME/knowplan/tab.sqlite``
(``~/.local/share/knowplan/tab.sqlite``). Only the default file is created and seeded with the
thesis's TAB on first use; a named one must exist unless ``init`` recreates it.
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["DB_VARIABLE", "default_database", "open_default_bank"]

DB_VARIABLE = "KNOWPLAN_TAB_DB"


def default_database() -> Path:
    """``$XDG_DATA_HOME/knowplan/tab.sqlite``, ``~/.local/share/knowplan/tab.sqlite`` without it."""
    data_home = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(data_home) / "knowplan" / "tab.sqlite"


def open_default_bank(db: str | Path | None = None, *, init: bool = False):
    """The ``tab.TestActionBank`` at ``db``, else ``$KNOWPLAN_TAB_DB``, else the default file
    (seeded when absent). ``init`` recreates the database (its taught tasks are lost)."""
    from tab.bank import TestActionBank

    named = db or os.environ.get(DB_VARIABLE)
    location = named or default_database()
    first_use = named is None and not Path(location).exists()
    return TestActionBank(location, init=init or first_use)
