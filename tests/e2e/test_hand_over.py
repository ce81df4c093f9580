"""A customer takes a delivered item from the counter (``Engine.hand_over``): it leaves the
simulated world and the KB, the next order of its class takes another instance, and once
every instance is gone the class cannot be ordered. Real engine on grocery.yaml."""

from __future__ import annotations

import pytest

from core.errors import DomainError
from knowplan import Engine


def _on_home(engine):
    return sorted(a["I"] for a in engine.kb.ask("on_physical", "I", engine.home))


@pytest.fixture(scope="module")
def engine(tmp_path_factory):
    with Engine("grocery", seed=0, report_path=tmp_path_factory.mktemp("hand_over") / "run.jsonl") as built:
        yield built


def test_only_a_delivered_item_can_be_handed_over(engine):
    item = sorted(engine.kb.individuals(cls="CoffeeCan"))[0]
    with pytest.raises(DomainError, match=f"'{item}' is not on {engine.home}"):
        engine.hand_over(item)
    with pytest.raises(DomainError, match="is not on"):
        engine.hand_over(7)
    assert item in engine.world.item_ids() and item in engine.kb.individuals(cls="Item")


def test_handed_over_items_leave_the_world_and_the_kb_until_the_class_is_sold_out(engine, tmp_path):
    cans = sorted(engine.kb.individuals(cls="CoffeeCan"))
    taken = []
    for number, _ in enumerate(cans):
        goal = engine.order("CoffeeCan")
        engine.report_path = tmp_path / f"order_{number}.jsonl"  # one report per order, as the web worker does
        report = engine.run(until_idle=False)
        assert report.success, report.status
        assert goal.item not in taken and _on_home(engine) == [goal.item]
        engine.hand_over(goal.item)
        taken.append(goal.item)
        assert _on_home(engine) == []
        assert goal.item not in engine.world.item_ids() and goal.item not in engine.kb.individuals(cls="Item")
    assert sorted(taken) == cans
    with pytest.raises(DomainError, match="No CoffeeCan available"):
        engine.order("CoffeeCan")
    engine.survey()  # the robot looks everywhere: what it sees never brings a taken can back
    assert not engine.kb.individuals(cls="CoffeeCan")
