"""The ``knowplan`` command: ``main`` parses and dispatches (``main``), ``say`` runs a spoken
command, ``bank`` the Test Action Bank's sub-commands."""

from knowplan.cli.main import main, parse_query

__all__ = ["main", "parse_query"]
