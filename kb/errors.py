"""The one exception root of knowplan.

Bad input (``SceneError``, ``FaultConfigError``, ``QueryError``, ``DomainError``,
``ReportError``, ``OptionError``, ``BackendError``) is kept apart from "no solution" (``PlanNotFound``,
``MotionInfeasible``), as networkx keeps ``NetworkXError`` apart from
``NetworkXUnfeasible``. The hierarchy lives in ``kb``
because ``kb`` is the bottom layer: every other package may import it.
"""

from __future__ import annotations


class KnowplanError(Exception):
    """Root of every error knowplan raises on purpose."""


class SceneError(KnowplanError, ValueError):
    """A scene file or scene description is malformed (names file, field and expectation)."""


class FaultConfigError(KnowplanError, ValueError):
    """A fault-injection configuration (``sim.FaultConfig``) is malformed (names the field)."""


class QueryError(KnowplanError, ValueError):
    """A knowledge-base query is malformed, names an unknown predicate, or Prolog raised."""


class DomainError(KnowplanError, ValueError):
    """A PDDL domain, problem or goal is malformed or names unknown symbols."""


class ReportError(KnowplanError, ValueError):
    """An execution report file cannot be read or written (names the file, line or path)."""


class OptionError(KnowplanError, ValueError):
    """An Engine, CLI or goal option (seed, priority, limit, ...) has a bad value (names it)."""


class BackendError(KnowplanError, LookupError):
    """A backend (planner, motion planner, loader, simulator) name is unknown or unusable."""


class Unsolvable(KnowplanError):
    """Root of the "no solution exists (within the limits)" errors."""


class PlanNotFound(Unsolvable):
    """The task planner found no plan; ``status`` carries the planner's own verdict."""

    def __init__(self, message: str, *, status: str = "UNSOLVABLE", why: str = ""):
        super().__init__(message)
        self.status = status
        self.why = why  # what makes it unsolvable, when known before planning (a contradiction)


class MotionInfeasible(Unsolvable):
    """No collision-free motion was found within the limits."""


MESSAGE_VALUE_CHARS = 80  # a value quoted in an error message is cut to this many characters


def shown(value: object, limit: int = MESSAGE_VALUE_CHARS) -> str:
    """``repr(value)`` cut to ``limit`` characters, for error messages: a 40-million-character
    value (a YAML anchor bomb, a 10,000-character command) must not become the message."""
    try:
        text = repr(value)
    except Exception:  # a broken __repr__ must not hide the real error
        text = f"<{type(value).__name__}>"
    text = text.encode("utf-8", "backslashreplace").decode("utf-8")  # lone surrogates print
    return text if len(text) <= limit else f"{text[:limit - 15]}... ({len(text)} chars)"
