"""The base of every TMI action handler (pycram's ``perform()``; unified-planning's
``solve()`` -> ``_solve()``): the public ``perform`` checks the bound arguments against
what the handler needs, then calls the handler's ``_perform``.

A handler is named by its action library entry (``handler: module:Class``); a user's own
package can provide one for a new action without editing knowplan.
"""

from __future__ import annotations

from typing import ClassVar

from core.errors import DomainError
from planners.actions import Outcome

from tmi.context import ActionRun, TmiContext, TmiMemory
from tmi.library import ActionSpec

__all__ = ["ActionHandler"]


class ActionHandler:
    """Performs one kind of symbolic action on the robot: precondition, plan, execute,
    postcondition, and a ``Cause`` when it fails.

    ``required`` names the bound arguments the handler reads (the library's parameter
    names); ``perform`` refuses an action without them with a ``DomainError``.
    """

    required: ClassVar[tuple[str, ...]] = ()

    def __init__(self, ctx: TmiContext, memory: TmiMemory):
        self.ctx = ctx
        self.memory = memory

    def perform(self, spec: ActionSpec, args: dict[str, str], run: ActionRun) -> Outcome:
        missing = [name for name in self.required if not args.get(name)]
        if missing:
            raise DomainError(f"{spec.name}{tuple(run.action.args)}: {type(self).__name__} needs the arguments "
                              f"{', '.join(missing)}; the library binds {', '.join(args) or 'none'}")
        return self._perform(spec, args, run)

    def _perform(self, spec: ActionSpec, args: dict[str, str], run: ActionRun) -> Outcome:
        raise NotImplementedError
