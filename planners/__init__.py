"""planners: task planning (unified-planning), the Task Manager, and motion planning.

Public names are imported lazily (PEP 562) so ``import planners`` stays cheap and
does not pull in unified-planning or OMPL until they are used.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "Action": "planners.actions", "Outcome": "planners.actions", "Cause": "planners.actions",
    "Executor": "planners.actions",
    "TaskPlanner": "planners.task", "Plan": "planners.task", "SymbolicState": "planners.task",
    "load_domain": "planners.task", "installed_engines": "planners.task",
    "symbolic_state": "planners.state",
    "TaskManager": "planners.manager", "Goal": "planners.manager", "GoalReport": "planners.manager",
    "GoalStatus": "planners.manager",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'planners' has no attribute {name!r}")
