"""knowplan: a knowledge-and-planning engine for service robots.

>>> import knowplan
>>> report = knowplan.plan_and_execute("(on coffee_can_1 counter_1)", scene="grocery")  # doctest: +SKIP
>>> report.success, [a.action for a in report.actions]                                 # doctest: +SKIP

Heavy layers (PyBullet, OMPL, SWI-Prolog, unified-planning) load on first use.
"""

from __future__ import annotations

import importlib
from typing import Any

from core.errors import (
    BackendError,
    DomainError,
    FaultConfigError,
    KnowplanError,
    MotionInfeasible,
    OptionError,
    PlanNotFound,
    QueryError,
    ReportError,
    SceneError,
)

_LAZY = {
    "Engine": "knowplan.engine",
    "plan_and_execute": "knowplan.engine",
    "knowledge_from_scene": "knowplan.assembly",
    "ExecutionReport": "knowplan.report",
    "ActionRecord": "knowplan.report",
    "FailureRecord": "knowplan.report",
    "backends": "knowplan.backends",
}

__all__ = [
    "BackendError", "DomainError", "FaultConfigError", "KnowplanError", "MotionInfeasible", "OptionError", "PlanNotFound",
    "QueryError", "ReportError", "SceneError",
    *sorted(_LAZY),
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        module = importlib.import_module(_LAZY[name])
        return module if name == "backends" else getattr(module, name)
    raise AttributeError(f"module 'knowplan' has no attribute {name!r}")
