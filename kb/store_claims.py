"""Claims of items in the shared store (``kb.store``): at most one robot holds an item,
over any SPARQL 1.1 store, however the robots' requests interleave.

A conditional insert (``INSERT ... WHERE FILTER NOT EXISTS``) is not enough: Oxigraph
(like most stores) runs concurrent updates at "repeatable read" isolation, so two updates
that each see no claim both write theirs. What every store does give is that one request is
atomic and that a read sees every update answered before it. On that, a claim is a ticket
of Lamport's bakery, one-shot per item:

1. write "choosing" for (item, me);
2. read the item's tickets, then, in one request, drop "choosing" and write my ticket
   ``1 + max`` (1 when there is none);
3. read until no other robot is choosing a ticket for the item (at most ``CLAIM_POLLS``);
4. the holder is the lowest ticket (ties: the smaller source id). A robot that does not
   hold it takes its ticket back.

A ticket written after step 3 is read is higher than mine, so the holder read in step 4
never changes until it releases its ticket: every robot reads the same holder. A robot
killed between 1 and 2 leaves "choosing" behind; the others wait ``CLAIM_POLLS`` reads and
then raise ``ClaimStuck`` naming it, and it clears its own mark when it attaches again.

``claim_steps`` is a generator that yields after each request, so a test can drive two
claimants through every interleaving; ``claim`` runs one to its end.
"""

from __future__ import annotations

import time
from typing import Any, Generator
from urllib.parse import quote

from core.errors import ClaimStuck
from kb import store_rdf as rdf

#: reads of "another robot is choosing its ticket" before the claim gives up (a work limit)
CLAIM_POLLS = 400
#: pause between two of those reads: the other robot needs a request or two to finish
POLL_S = 0.005


def ticket_iri(item: str, source: str) -> str:
    return f"<urn:knowplan:claim:{quote(item, safe='')}:{quote(source, safe='')}>"


def _tickets(backend: Any, item: str) -> dict[str, int]:
    rows = backend.query(rdf.PREFIXES + f"SELECT ?src ?n WHERE {{ ?t kpw:ticketFor {rdf.iri(item)} ; "
                                        "kpw:holder ?src ; kpw:number ?n }")
    return {str(row["src"]): int(row["n"]) for row in rows}


def _choosing(backend: Any, item: str, source: str) -> list[str]:
    rows = backend.query(rdf.PREFIXES + f"SELECT ?src WHERE {{ {rdf.iri(item)} kpw:choosing ?src }}")
    return sorted(str(row["src"]) for row in rows if str(row["src"]) != source)


def holder_of(tickets: dict[str, int]) -> str | None:
    """The lowest ticket's source (ties: the smaller source id); None without tickets."""
    return min(tickets, key=lambda source: (tickets[source], source)) if tickets else None


def claim_steps(backend: Any, item: str, source: str, *, url: str = "") -> Generator[str, None, str]:
    """Claim ``item`` for ``source``; yields ``"request"`` after each request and ``"wait"``
    after a read that found another robot choosing; returns the holder's source."""
    node, me = rdf.iri(item), rdf.string(source)
    if source not in _tickets(backend, item):
        yield "request"
        backend.update(rdf.PREFIXES + f"INSERT DATA {{ {node} kpw:choosing {me} }}")
        yield "request"
        number = 1 + max(_tickets(backend, item).values(), default=0)
        yield "request"
        ticket = ticket_iri(item, source)
        backend.update(rdf.PREFIXES + f"DELETE DATA {{ {node} kpw:choosing {me} }} ;\n"
                       f"INSERT DATA {{ {ticket} kpw:ticketFor {node} ; kpw:holder {me} ; kpw:number {number} }}")
        yield "request"
    for _ in range(CLAIM_POLLS):
        choosing = _choosing(backend, item, source)
        if not choosing:
            break
        yield "wait"
    else:
        raise ClaimStuck(f"store {url}: item {item!r}: robot(s) {', '.join(map(repr, choosing))} "
                         f"still choosing a claim ticket after {CLAIM_POLLS} reads; a robot killed mid-claim "
                         "leaves this mark, and it is cleared when that robot attaches to the store again")
    yield "request"
    holder = holder_of(_tickets(backend, item))
    if holder != source:
        yield "request"
        release(backend, item, source)
    return holder


def claim(backend: Any, item: str, source: str, *, url: str = "") -> str:
    """Run ``claim_steps`` to its end, pausing ``POLL_S`` after each wait; the holder."""
    steps = claim_steps(backend, item, source, url=url)
    try:
        while True:
            if next(steps) == "wait":
                time.sleep(POLL_S)
    except StopIteration as finished:
        return finished.value


def release(backend: Any, item: str, source: str) -> None:
    """Take back ``source``'s ticket (and mark) of ``item``: the next lowest ticket holds it."""
    ticket = ticket_iri(item, source)
    backend.update(rdf.PREFIXES + f"DELETE WHERE {{ {ticket} ?p ?o }} ;\n"
                   f"DELETE DATA {{ {rdf.iri(item)} kpw:choosing {rdf.string(source)} }}")


def clear_choosing(backend: Any, source: str) -> None:
    """Drop every "choosing" mark of ``source`` (it was killed mid-claim and attaches again)."""
    backend.update(rdf.PREFIXES + f"DELETE WHERE {{ ?item kpw:choosing {rdf.string(source)} }}")


def holders(backend: Any) -> dict[str, str]:
    """item id -> the source holding it, for every item with a ticket."""
    rows = backend.query(rdf.PREFIXES + "SELECT ?item ?src ?n WHERE { ?t kpw:ticketFor ?item ; "
                                        "kpw:holder ?src ; kpw:number ?n }")
    tickets: dict[str, dict[str, int]] = {}
    for row in rows:
        tickets.setdefault(rdf.local(row["item"]), {})[str(row["src"])] = int(row["n"])
    return {item: holder_of(by_source) for item, by_source in sorted(tickets.items())}
