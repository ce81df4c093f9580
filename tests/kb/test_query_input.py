"""Odd query input gives answers with the right meaning or a QueryError, never a crash or a wrong answer."""

import http.server
import math
import threading

import pytest

from kb import QueryError
from kb.raw_query import RAW_QUERY_MAX_CHARS

from .conftest import put, shelf


def scene(kb):
    shelf(kb)   # levels 0, 1, 2
    put(kb, "coffee_can_1", 2.0, 0.0, 0.45)
    put(kb, "coffee_can_2", 2.0, 0.2, 0.85)


@pytest.mark.parametrize("level", [2 ** 64, 2 ** 64 + 1, -(2 ** 64), 2 ** 63, 10 ** 30])
def test_integers_beyond_64_bits_keep_their_value(kb, level):
    scene(kb)
    assert kb.ask("on_level", "O", "display_1", 0) == [{"O": "coffee_can_1"}]
    assert kb.ask("on_level", "O", "display_1", level) == []        # no wrap-around to level 0
    assert kb.ask_raw(f"X is {level} + 1") == [{"X": level + 1}]


def test_big_integers_round_trip_through_tell(kb):
    kb.declare_told("order_of", 2)
    kb.tell("order_of", "coffee_can_1", 2 ** 70)
    assert kb.ask("order_of", "O", "N") == [{"O": "coffee_can_1", "N": 2 ** 70}]
    assert kb.ask("order_of", "O", 2 ** 70 - 2 ** 64) == []


@pytest.mark.parametrize("value", [float("nan"), float("inf"), float("-inf")])
def test_non_finite_floats_are_refused(kb, value):
    scene(kb)
    with pytest.raises(QueryError, match=r"ask: argument (nan|inf|-inf) is not a finite number"):
        kb.ask("on_level", "O", "display_1", value)
    with pytest.raises(QueryError, match=r"tell\(not_found, \.\.\.\): argument (nan|inf|-inf) is not a finite"):
        kb.tell("not_found", "coffee_can_1", value)
    with pytest.raises(QueryError, match="not a finite"):
        kb.ask("on_level", "O", "display_1", [1.0, value])


def test_inf_and_nan_answers_decode(kb):
    rows = kb.ask_raw("X is inf, Y is -inf, Z is nan, W = [X, 1.5]")
    assert rows[0]["X"] == math.inf and rows[0]["Y"] == -math.inf and math.isnan(rows[0]["Z"])
    assert rows[0]["W"] == [math.inf, 1.5]


LONE = "coffee_\udc80"


def test_lone_surrogates_are_query_errors(kb):
    scene(kb)
    with pytest.raises(QueryError, match=r"lone surrogate"):
        kb.ask("on_physical", LONE, "display_1")
    with pytest.raises(QueryError, match=r"lone surrogate"):
        kb.tell("not_found", LONE, "display_1")
    with pytest.raises(QueryError, match=r"lone surrogate"):
        kb.ask_raw(f"on_physical('{LONE}', X)")
    with pytest.raises(QueryError, match=r"lone surrogate"):
        kb.add_item(LONE, "CoffeeCan", size=(0.07, 0.07, 0.12))
    assert LONE not in kb.individuals()                 # a refused id is not half-registered
    with pytest.raises(QueryError, match=r"lone surrogate"):
        kb.retract("not_found", LONE, "X")
    assert kb.ask("on_physical", "X", "display_1") == [{"X": "coffee_can_1"}, {"X": "coffee_can_2"}]


@pytest.mark.parametrize("predicate", [123, None, 1.5, ["on_physical"], b"on_physical"])
def test_a_predicate_that_is_not_a_name_is_a_query_error(kb, predicate):
    with pytest.raises(QueryError, match="predicate must be a name"):
        kb.ask(predicate, "X", "Y")
    with pytest.raises(QueryError, match="predicate must be a name"):
        kb.tell(predicate, "a", "b")
    with pytest.raises(QueryError, match="predicate must be a name"):
        kb.retract(predicate, "a", "b")
    with pytest.raises(QueryError, match="expected a Prolog goal as text"):
        kb.ask_raw(predicate)


def test_huge_and_deeply_nested_goal_texts_are_query_errors(kb):
    with pytest.raises(QueryError, match=f"at most {RAW_QUERY_MAX_CHARS}"):
        kb.ask_raw("X = " + "f(" * 5000 + "a" + ")" * 5000)
    with pytest.raises(QueryError, match=f"at most {RAW_QUERY_MAX_CHARS}"):
        kb.ask_raw("X = '" + "a" * 1_000_000 + "'")
    depth = (RAW_QUERY_MAX_CHARS - 10) // 2
    try:   # within the length limit: an answer, or a QueryError; never a RecursionError or a crash
        rows = kb.ask_raw("X = " + "[" * depth + "]" * depth)
    except QueryError as error:
        assert "nested too deeply" in str(error)
    else:
        assert len(rows) == 1
    assert kb.ask_raw("(" * 3000 + "true" + ")" * 3000) == [{}]
    assert kb.ask_raw("X = 1") == [{"X": 1}]


class _RecordingHandler(http.server.BaseHTTPRequestHandler):
    requests: list = []

    def do_GET(self):  # noqa: N802 (http.server naming)
        self.requests.append(self.path)
        self.send_response(500)
        self.end_headers()

    do_POST = do_GET

    def log_message(self, *args):
        pass


@pytest.fixture
def local_endpoint():
    """A real HTTP server on localhost that records every request it gets."""
    _RecordingHandler.requests = []
    server = http.server.HTTPServer(("127.0.0.1", 0), _RecordingHandler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}", _RecordingHandler.requests
    server.shutdown()
    server.server_close()


def test_sparql_service_and_remote_datasets_are_refused(kb, local_endpoint):
    url, requests = local_endpoint
    scene(kb)
    queries = [
        f"SELECT ?x WHERE {{ SERVICE <{url}/sparql> {{ ?x ?p ?o }} }}",
        f"SELECT ?x WHERE {{ ?x a kp:CoffeeCan . {{ {{ sErViCe SILENT <{url}/s> {{ ?x ?p ?o }} }} }} }}",
        f"SELECT ?x WHERE {{ ?x a kp:CoffeeCan FILTER EXISTS {{ SERVICE <{url}/e> {{ ?x ?p ?o }} }} }}",
        f"SELECT ?x WHERE {{ {{ SELECT ?x WHERE {{ SERVICE <{url}/n> {{ ?x ?p ?o }} }} }} }}",
        f"SELECT ?x FROM <{url}/g> WHERE {{ ?x ?p ?o }}",
        f"SELECT ?x FROM NAMED <{url}/g> WHERE {{ GRAPH ?g {{ ?x ?p ?o }} }}",
    ]
    for query in queries:
        with pytest.raises(QueryError, match=r"(SERVICE|FROM).* would reach the network"):
            kb.sparql(query)
    assert requests == []
    assert {row["x"] for row in kb.sparql("SELECT ?x WHERE { ?x a kp:CoffeeCan }")} == {"coffee_can_1", "coffee_can_2"}


def test_sparql_service_when_enabled_does_reach_the_endpoint(kb, local_endpoint):
    url, requests = local_endpoint   # shows the refusal above is what keeps the endpoint quiet
    with pytest.raises(QueryError, match="SPARQL query failed"):
        kb.sparql(f"SELECT ?x WHERE {{ SERVICE <{url}/sparql> {{ ?x ?p ?o }} }}", allow_service=True)
    assert requests


@pytest.mark.parametrize("query", ["SELECT WHERE {", "LOAD <http://example.org/data>", "SELEKT ?x", "", None, 42])
def test_malformed_sparql_is_a_query_error(kb, query):
    with pytest.raises(QueryError, match="sparql: "):
        kb.sparql(query)
