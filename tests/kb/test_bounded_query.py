"""Every query is bounded: an inference budget (counts work) and a wall-clock safety net."""

import threading
import time

import pytest

from kb import KnowledgeBase, QueryError
from kb.raw_query import QUERY_INFERENCE_LIMIT, QUERY_TIME_LIMIT_S

from .conftest import put, shelf

RUNAWAY = "between(1, inf, X), fail"


def scene(kb):
    shelf(kb)
    for index in range(6):
        put(kb, f"coffee_can_{index}", 1.85 + 0.06 * (index % 3), -0.4 + 0.15 * index, 0.85)


def test_the_inference_limit_stops_a_runaway_query(kb):
    scene(kb)
    started = time.monotonic()
    with pytest.raises(QueryError, match=r"ask_raw: query exceeded 100,000 inferences"):
        kb.ask_raw(RUNAWAY, inference_limit=100_000)
    assert time.monotonic() - started < 5
    assert kb.ask("located", "coffee_can_0") == [{}]          # the engine still answers


def test_the_time_limit_stops_a_query_the_inference_limit_does_not(kb):
    started = time.monotonic()
    with pytest.raises(QueryError, match=r"ask_raw: query exceeded 1\.0 s"):
        kb.ask_raw(RUNAWAY, inference_limit=10 ** 15, time_limit_s=1)
    assert 0.9 < time.monotonic() - started < 8


def test_the_default_limits_apply_when_none_is_given(kb):
    assert QUERY_INFERENCE_LIMIT * 1e-6 < 60 * QUERY_TIME_LIMIT_S   # the inference budget fires first
    with pytest.raises(QueryError, match=f"{QUERY_INFERENCE_LIMIT:,} inferences"):
        kb.ask_raw(RUNAWAY)


def test_ask_takes_the_same_limits(kb):
    scene(kb)
    full = kb.ask("near", "A", "B")
    assert full   # a normal query fits the default budget
    with pytest.raises(QueryError, match=r"ask\(near/2\): query exceeded 20 inferences"):
        kb.ask("near", "A", "B", inference_limit=20)
    assert kb.ask("near", "A", "B", inference_limit=1_000_000, time_limit_s=60) == full


def test_kb_wide_defaults_and_updates_are_not_bounded():
    kb = KnowledgeBase(loader="rdflib", inference_limit=50)
    try:
        scene(kb)   # world-model updates are not queries: they run whatever the budget
        with pytest.raises(QueryError, match="50 inferences"):
            kb.ask("on_physical", "X", "display_1")
        with pytest.raises(QueryError, match="50 inferences"):
            kb.ask_raw("between(1, 100, X), fail")
        assert len(kb.ask("on_physical", "X", "display_1", inference_limit=1_000_000)) == 6
    finally:
        kb.close()


@pytest.mark.parametrize("options, message", [
    ({"inference_limit": 0}, "inference_limit must be a positive int"),
    ({"inference_limit": 1.5}, "inference_limit must be a positive int"),
    ({"inference_limit": True}, "inference_limit must be a positive int"),
    ({"time_limit_s": 0}, "time_limit_s must be a positive finite"),
    ({"time_limit_s": float("inf")}, "time_limit_s must be a positive finite"),
    ({"time_limit_s": "1"}, "time_limit_s must be a positive finite"),
])
def test_bad_limits_are_query_errors(kb, options, message):
    with pytest.raises(QueryError, match=message):
        kb.ask_raw("true", **options)
    with pytest.raises(QueryError, match=message):
        kb.ask("located", "X", **options)
    with pytest.raises(QueryError, match=message):
        KnowledgeBase(loader="rdflib", **options)


def test_a_bounded_runaway_releases_the_lock_for_other_threads(kb):
    scene(kb)
    limit_s = 3.0
    outcome: dict = {}
    running = threading.Event()

    def runaway():
        running.set()
        try:
            kb.ask_raw(RUNAWAY, inference_limit=10 ** 15, time_limit_s=limit_s)
        except QueryError as error:
            outcome["runaway"] = str(error)
        outcome["runaway_done"] = time.monotonic()

    def other():
        outcome["answer"] = kb.ask("on_physical", "X", "display_1")
        outcome["other_done"] = time.monotonic()

    first = threading.Thread(target=runaway)
    started = time.monotonic()
    first.start()
    running.wait()
    time.sleep(0.3)   # let the runaway take the process-wide Prolog lock
    second = threading.Thread(target=other)
    second.start()
    first.join(limit_s + 30)
    second.join(limit_s + 30)
    assert not first.is_alive() and not second.is_alive()
    assert "exceeded 3.0 s" in outcome["runaway"]
    assert sorted(row["X"] for row in outcome["answer"]) == [f"coffee_can_{i}" for i in range(6)]
    assert outcome["other_done"] - started < limit_s + 10
