"""SPARQL over the KB stays local: no ``SERVICE`` calls and no ``FROM``/``FROM NAMED`` loads.

rdflib evaluates ``SERVICE <http://...>`` by sending an HTTP request and loads the graphs
named by ``FROM`` / ``FROM NAMED`` from their IRIs. The query is parsed first and its
algebra is searched (in nested groups, sub-selects and ``EXISTS`` filters too), so the
check sees what rdflib would run, whatever the spelling. ``LOAD`` is an update, which
``KnowledgeBase.sparql`` never runs (it is a syntax error for a query).
"""

from __future__ import annotations

from typing import Any

from core.errors import QueryError, shown

#: Prefixes added to a query that does not declare ``kp:`` (as ``kb.graph.sparql_rows`` does).
SPARQL_PREFIXES = "PREFIX kp: <http://knowplan.org/ontology#>\nPREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#>\n"


def check_sparql(query: Any, *, allow_service: bool = False) -> None:
    """Parse ``query``; raise QueryError when it is malformed or (unless ``allow_service``)
    would reach the network through SERVICE or FROM / FROM NAMED."""
    from rdflib.plugins.sparql import prepareQuery

    if not isinstance(query, str) or not query.strip():
        raise QueryError(f"sparql: expected a SPARQL query as text, got {shown(query)}")
    text = query if "PREFIX kp:" in query else SPARQL_PREFIXES + query
    try:
        parsed = prepareQuery(text)
    except Exception as error:  # pyparsing.ParseException and rdflib's own errors
        raise QueryError(f"sparql: malformed SPARQL query: {error}") from None
    if allow_service:
        return
    found = _remote_parts(parsed.algebra)
    if found:
        raise QueryError(f"sparql: {found} would reach the network and is not allowed "
                         "(pass allow_service=True to permit it)")


def _remote_parts(node: Any) -> str | None:
    """The first SERVICE / FROM clause in a parsed algebra tree, described, or None."""
    from rdflib.plugins.sparql.parserutils import CompValue

    stack = [node]
    while stack:
        value = stack.pop()
        if isinstance(value, CompValue):
            fields = dict(value)  # CompValue.get() has its own signature: read it as a plain dict
            if value.name == "ServiceGraphPattern":
                term = fields.get("term", "")
                return f"SERVICE {term.n3() if hasattr(term, 'n3') else term}"
            if value.name == "DatasetClause":
                named = fields.get("named")
                return f"FROM NAMED <{named}>" if named is not None else f"FROM <{fields.get('default')}>"
            stack.extend(value.values())
        elif isinstance(value, dict):
            stack.extend(value.values())
        elif isinstance(value, (list, tuple, set)):
            stack.extend(value)
    return None
