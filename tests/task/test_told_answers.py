"""The told facts of the Task Manager: asked before any is declared, declared twice, retracted
when none was told. Only the KB's QueryError of the meant case is caught; nothing else is."""

from __future__ import annotations

import pytest

from core.errors import QueryError
from planners.actions import Action
from planners.reactions.reactor import TOLD, Reactor
from planners.reactions.table import load_recovery
from planners.state import MOVED_FOR, NO_RELEASE, told_answers
from planners.task import load_domain

from .conftest import make_kb


@pytest.fixture
def kb():
    knowledge = make_kb({"coffee_can_1": "display_1", "cookie_box_1": "display_1"})
    yield knowledge
    knowledge.close()


def test_a_predicate_never_declared_has_no_answers(kb):
    with pytest.raises(QueryError, match="Unknown predicate 'moved_for'"):  # what told_answers catches
        kb.ask(MOVED_FOR, "X", "I")
    assert told_answers(kb, MOVED_FOR, "X", "I") == []
    with pytest.raises(QueryError, match="Unknown class 'NoSuchClass'"):  # what planners.state's class filter catches
        kb.individuals(cls="NoSuchClass")


def test_other_errors_are_not_swallowed(kb):
    with pytest.raises(AttributeError):
        told_answers(kb.ontology, MOVED_FOR, "X", "I")   # not a KB: a bug, not "never declared"


def test_the_reactor_declares_once_and_retracts_nothing_told_without_error(kb):
    table = load_recovery(load_domain("fulfillment"))
    reactor = Reactor(kb, table)
    Reactor(kb, table)   # declared already, or computed (occludes): no error
    assert all(name in kb.known_predicates() for name in TOLD)
    reactor.goal_done()   # nothing told yet
    kb.tell(NO_RELEASE, "counter_1", "display_1")
    kb.tell(MOVED_FOR, "coffee_can_1", "coffee_can_1")
    reactor.goal_done()
    assert told_answers(kb, NO_RELEASE, "T", "F") == [] and told_answers(kb, MOVED_FOR, "X", "I") != []


def test_a_release_retracts_what_was_told_of_the_item_and_nothing_told_is_no_error(kb):
    reactor = Reactor(kb, load_recovery(load_domain("fulfillment")))
    release = Action("ReleaseObject", ("robot_1", "coffee_can_1", "counter_1"))
    reactor.succeeded(release)   # nothing told: the occlusion would have been computed
    kb.tell("occludes", "coffee_can_1", "cookie_box_1")
    kb.tell(NO_RELEASE, "counter_1", "display_1")
    reactor.succeeded(release)
    assert kb.ask("occludes", "coffee_can_1", "T") == [] and told_answers(kb, NO_RELEASE, "T", "F") == []
