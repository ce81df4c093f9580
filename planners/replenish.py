"""The replenishment rule of the Task Manager: restock a display that lacks an item class its
storage holds (roles from the KB), and never retry a restock that failed on its own."""

from __future__ import annotations

from planners.goals import REPLENISH_PRIORITY, Goal
from planners.state import storage_places
from planners.task import SymbolicState


class Replenishing:
    """Mixed into ``TaskManager``: uses its ``kb``, ``reports``, ``post_goal``, ``_state`` and
    ``_entries``."""

    def check_replenishment(self) -> list[Goal]:
        """Post a restock goal for each item class a storage has but a display lacks (KB roles)."""
        storages = storage_places(self.kb)
        state = self._state()
        posted: list[Goal] = []
        for display in self.kb.with_role("display"):
            posted += self._restock(display, storages, state)
        return posted

    def _restock(self, display: str, storages: list[str], state: SymbolicState) -> list[Goal]:
        on_display = {i for i in state.objects if state.holds("on", i, display) or state.holds("candidate", i, display)}
        shown = {self.kb.class_of(i) for i in on_display}
        wanted = {e.goal.item for e in self._entries()}
        # A restock that failed once is not retried on its own: the rule would post it
        # again at every idle moment and the robot would loop on the same failure.
        failed = {r.goal.item for r in self.reports if r.goal.kind == "replenish" and not r.success}
        posted: list[Goal] = []
        for item in sorted(state.of_type("item")):
            cls = self.kb.class_of(item)
            in_storage = any(state.holds("on", item, s) or state.holds("candidate", item, s) for s in storages)
            if cls in shown or not in_storage or item in wanted | failed:
                continue
            goal = Goal(f"(on {item} {display})", REPLENISH_PRIORITY, "replenish", f"replenish_{cls}", item=item, cls=cls)
            posted.append(self.post_goal(goal))
            shown.add(cls)
        return posted
