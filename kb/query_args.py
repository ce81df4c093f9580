"""How ``KnowledgeBase.ask``/``tell`` arguments become Prolog terms: variables, constants, lists.

``ask()`` convention: a ``Var`` or a capitalised string is a variable, anything else a
constant; ``Const("Item")`` or a Prolog-quoted ``"'Item'"`` is a constant even when
capitalised. ``tell()`` arguments are constants only.
"""

from __future__ import annotations

import math
from typing import Any

from core.errors import QueryError, shown
from kb.prolog import Var, utf8


def _is_variable_name(value: str) -> bool:
    return bool(value) and (value[0].isupper() or value[0] == "_")


class Const(str):
    """A constant even when capitalised: ``kb.ask("instance_of", "X", Const("Item"))``."""


def _finite(value: float, what: str) -> float:
    """Prolog floats are finite here: nan/inf arguments would compare against nothing sensibly."""
    if not math.isfinite(value):
        raise QueryError(f"{what}: argument {shown(value)} is not a finite number")
    return value


def _text(value: str, what: str) -> str:
    utf8(value, f"{what}: argument")
    return value


def query_arg(value: Any) -> Any:
    """ask() convention: Var or capitalised string = variable; anything else a constant.

    ``Const("Item")`` and a Prolog-quoted string ``"'Item'"`` are constants. Integers of any
    size are exact; nan/inf and lone surrogates are QueryErrors."""
    if isinstance(value, Var):
        return value
    if isinstance(value, Const):
        return _text(str(value), "ask")
    if isinstance(value, str):
        _text(value, "ask")
        if len(value) >= 2 and value[0] == value[-1] == "'":
            return value[1:-1]
        return Var(value) if _is_variable_name(value) else value
    if isinstance(value, (list, tuple)):
        return [query_arg(item) for item in value]
    if isinstance(value, (bool, int)):
        return value
    if isinstance(value, float) or hasattr(value, "__float__"):
        return _finite(float(value), "ask")
    raise QueryError(f"Query argument {shown(value)} ({type(value).__name__}): expected str, number, list or Var")


def fact_arg(value: Any, predicate: str) -> Any:
    """tell() arguments are constants; ids must be printable."""
    if isinstance(value, Var):
        raise QueryError(f"tell({predicate}, ...): arguments must be constants, got variable {value.name}")
    if isinstance(value, str):
        if any(ord(ch) < 32 or ord(ch) == 127 for ch in value):
            raise QueryError(f"tell({predicate}, ...): argument {shown(value)} contains control characters")
        return _text(value, f"tell({predicate}, ...)")
    if isinstance(value, (list, tuple)):
        return [fact_arg(item, predicate) for item in value]
    if isinstance(value, (bool, int)):
        return value
    if isinstance(value, float):
        return _finite(value, f"tell({predicate}, ...)")
    raise QueryError(f"tell({predicate}, ...): argument {shown(value)}: expected str, number or list")
