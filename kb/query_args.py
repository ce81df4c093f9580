"""How ``KnowledgeBase.ask``/``tell`` arguments become Prolog terms: variables, constants, lists.

``ask()`` convention: a ``Var`` or a capitalised string is a variable, anything else a
constant; ``Const("Item")`` or a Prolog-quoted ``"'Item'"`` is a constant even when
capitalised. ``tell()`` arguments are constants only.
"""

from __future__ import annotations

from typing import Any

from kb.errors import QueryError
from kb.prolog import Var


def _is_variable_name(value: str) -> bool:
    return bool(value) and (value[0].isupper() or value[0] == "_")


class Const(str):
    """A constant even when capitalised: ``kb.ask("instance_of", "X", Const("Item"))``."""


def query_arg(value: Any) -> Any:
    """ask() convention: Var or capitalised string = variable; anything else a constant.

    ``Const("Item")`` and a Prolog-quoted string ``"'Item'"`` are constants."""
    if isinstance(value, Var):
        return value
    if isinstance(value, Const):
        return str(value)
    if isinstance(value, str):
        if len(value) >= 2 and value[0] == value[-1] == "'":
            return value[1:-1]
        return Var(value) if _is_variable_name(value) else value
    if isinstance(value, (list, tuple)):
        return [query_arg(item) for item in value]
    if isinstance(value, (bool, int, float)):
        return value
    if hasattr(value, "__float__"):
        return float(value)
    raise QueryError(f"Query argument {value!r} ({type(value).__name__}): expected str, number, list or Var")


def fact_arg(value: Any, predicate: str) -> Any:
    """tell() arguments are constants; ids must be printable."""
    if isinstance(value, Var):
        raise QueryError(f"tell({predicate}, ...): arguments must be constants, got variable {value.name}")
    if isinstance(value, str):
        if any(ord(ch) < 32 or ord(ch) == 127 for ch in value):
            raise QueryError(f"tell({predicate}, ...): argument {value!r} contains control characters")
        return value
    if isinstance(value, (list, tuple)):
        return [fact_arg(item, predicate) for item in value]
    if isinstance(value, (bool, int, float)):
        return value
    raise QueryError(f"tell({predicate}, ...): argument {value!r}: expected str, number or list")
