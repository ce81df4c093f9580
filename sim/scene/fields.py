"""Field types of scene files: numbers that must be finite and bounded, vectors, colours, ids.

Every float field of a scene takes ``Number``: an int or a float, never a boolean
(``mass: true`` is not 1.0), a string, NaN, infinity or a magnitude above
``MAX_MAGNITUDE``. Messages quote values through ``core.errors.shown`` (cut to 80 chars).
"""

from __future__ import annotations

import math
import numbers
import re
from typing import Annotated, Any

from pydantic import BeforeValidator

from core.errors import shown

ID_PATTERN = re.compile(r"[a-z][a-z0-9_]*")
#: longest id (characters)
MAX_ID_CHARS = 100
#: largest magnitude of any number in a scene (metres, radians, kilograms, pixels)
MAX_MAGNITUDE = 1e4


def _is_number(value: Any) -> bool:
    """A real number, not a boolean (``true`` is not 1.0) and not a string."""
    kind = type(value)
    if kind is float or kind is int:  # the common case, fast
        return True
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and kind.__name__ != "bool_"


def _finite(value: Any) -> float:
    """A number (int or float) that is finite and at most ``MAX_MAGNITUDE`` in size."""
    if not _is_number(value):
        raise ValueError(f"expected a number, got {shown(value)}")
    if isinstance(value, numbers.Integral) and abs(value) > MAX_MAGNITUDE:  # also ints too big for a float
        raise ValueError(f"expected a number of magnitude at most {MAX_MAGNITUDE:g}, got {shown(value)}")
    try:
        number = float(value)
    except (OverflowError, ValueError):
        number = math.inf
    if not math.isfinite(number):
        raise ValueError(f"expected a finite number, got {shown(value)}")
    if abs(number) > MAX_MAGNITUDE:
        raise ValueError(f"expected a number of magnitude at most {MAX_MAGNITUDE:g}, got {shown(value)}")
    return number


def _integer(value: Any) -> int:
    if not (isinstance(value, numbers.Integral) and _is_number(value)):
        raise ValueError(f"expected an integer, got {shown(value)}")
    if abs(value) > MAX_MAGNITUDE:
        raise ValueError(f"expected an integer of magnitude at most {MAX_MAGNITUDE:g}, got {shown(value)}")
    return int(value)


#: every float field: ints accepted, booleans, strings, NaN, inf and huge magnitudes refused
Number = Annotated[float, BeforeValidator(_finite)]
Integer = Annotated[int, BeforeValidator(_integer)]


def _numbers(value: Any, count: int, *, positive: bool, what: str) -> list[float]:
    """Parse a list of ``count`` numbers, with a message that shows what was given."""
    expected = f"expected {count} {'positive ' if positive else ''}{what}"
    if not (isinstance(value, (list, tuple)) and len(value) == count and all(_is_number(v) for v in value)):
        raise ValueError(f"{expected}, got {shown(value)}")
    try:
        floats = [_finite(v) for v in value]
    except ValueError as error:
        raise ValueError(f"{expected}: {error}") from None
    if positive and not all(v > 0 for v in floats):
        raise ValueError(f"{expected}, got {shown(value)}")
    return floats


Size3 = Annotated[list[float], BeforeValidator(lambda v: _numbers(v, 3, positive=True, what="numbers"))]
Vec2 = Annotated[list[float], BeforeValidator(lambda v: _numbers(v, 2, positive=False, what="numbers"))]
Vec3 = Annotated[list[float], BeforeValidator(lambda v: _numbers(v, 3, positive=False, what="numbers"))]


def _colour(value: Any) -> list[float]:
    if isinstance(value, (list, tuple)) and len(value) == 3:
        value = [*value, 1.0]
    ok = isinstance(value, (list, tuple)) and len(value) == 4 and all(
        _is_number(v) and 0.0 <= v <= 1.0 for v in value
    )
    if not ok:
        raise ValueError(f"expected 3 or 4 numbers in [0, 1] (r, g, b[, a]), got {shown(value)}")
    return [float(v) for v in value]


Colour = Annotated[list[float], BeforeValidator(_colour)]


def check_id(value: str) -> str:
    """``value`` when it is a snake_case id of at most ``MAX_ID_CHARS`` characters (the scene
    models' id validators), else ValueError naming the value and what was expected."""
    if len(value) > MAX_ID_CHARS or not ID_PATTERN.fullmatch(value):
        raise ValueError(f"expected a snake_case id like 'coffee_can_1' (at most {MAX_ID_CHARS} characters), "
                         f"got {shown(value)}")
    return value
