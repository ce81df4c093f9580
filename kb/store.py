"""The world model mirrored as RDF into a SPARQL store several robots share.

A ``WorldStore`` is opened by URL (``open_store``): a path (or ``oxigraph:PATH``) is an
embedded Oxigraph store on disk (``pyoxigraph``; one process at a time);
``http://HOST:PORT[/dataset]`` is any SPARQL 1.1 endpoint (``oxigraph serve``, Fuseki)
serving ``/query`` and ``/update`` under that URL. An unreachable URL, or a store of
another format version, is an error at once, before anything is built on it.

``attach(kb, source=robot_id)``:

- checks the ontology stamp (a store written with another vocabulary is a
  ``StoreMismatch``), writes the KB's a-priori individuals, and replays every event the
  store holds into the KB, in time order: a restarted Engine resumes the world model, and
  no event is written twice (an event's IRI is a hash of its content and source);
- mirrors every event the KB records from then on (perception, belief retraction, grasp,
  release, base motion, hand-over) in the ontology's vocabulary (``kp:objectActedOn``,
  ``kp:startTime``, ``kp:eventOccursAt`` -> ``kp:Pose``, as ``kb.graph.rdf_graph``).

``sync()`` reads what other sources wrote since the last sync. Conflicting beliefs are
settled by time: the KB's belief of an object is its latest perception, whoever made it.
Prolog stays the engine of the spatial rules; the store is the durable, shared record.
When the endpoint stops answering mid-run, events wait in memory (the KB keeps working),
are written when it answers again, and each outage is kept in ``gaps``.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

from core.errors import KnowplanError, QueryError, StoreMismatch, StoreUnavailable
from kb import store_claims as claims
from kb import store_rdf as rdf
from kb.world import Event, Individual

if TYPE_CHECKING:
    from kb.knowledge_base import KnowledgeBase


#: at most this many new events are asked for by their feed keys; more are read by one scan
FEED_BATCH = 500


class WorldStore:
    """One store, by URL; see the module docstring. Attach at most one KB."""

    def __init__(self, url: str | os.PathLike):
        self.url = os.fspath(url)
        self._backend = rdf.open_backend(self.url)
        stamp = self._ask_stamp()
        if stamp.get("version") is not None and stamp["version"] != rdf.FORMAT_VERSION:
            raise StoreMismatch(f"store {self.url}: written in format version {stamp['version']}, "
                                f"this knowplan reads version {rdf.FORMAT_VERSION}")
        self._stamp = stamp
        self.kb: KnowledgeBase | None = None
        self.source = ""
        self._known: set[str] = set()          # event IRIs in the store or written by us
        self._seq = 0
        self._watermarks: dict[str, int] = {}  # source -> highest seq read
        self._pending: list[str] = []          # updates the endpoint did not take yet, in order
        self._replaying = False
        self.gaps: list[dict[str, Any]] = []
        self.written = 0
        self.latest_time: float | None = None  # the latest event time read from the store

    # ------------------------------------------------------------ stamp
    def _ask_stamp(self) -> dict[str, Any]:
        rows = self._backend.query(rdf.PREFIXES + f"SELECT ?v ?o WHERE {{ OPTIONAL {{ <{rdf.STAMP}> kpw:formatVersion ?v }} "
                                   f"OPTIONAL {{ <{rdf.STAMP}> kpw:ontology ?o }} }}")
        row = rows[0] if rows else {}
        return {"version": row.get("v"), "ontology": row.get("o")}

    def _check_ontology(self, kb: "KnowledgeBase") -> None:
        digest = rdf.ontology_digest(kb)
        if self._stamp.get("ontology") not in (None, digest):
            raise StoreMismatch(f"store {self.url}: written with ontology vocabulary {self._stamp['ontology']}, "
                                f"this KB's is {digest} (another ontology or scene classes); use another store")
        if self._stamp.get("ontology") is None:
            self._backend.update(rdf.PREFIXES + f"INSERT DATA {{ <{rdf.STAMP}> kpw:formatVersion {rdf.FORMAT_VERSION} ; "
                                 f"kpw:ontology {rdf.string(digest)} . }}")

    # ----------------------------------------------------------- attach
    def attach(self, kb: "KnowledgeBase", *, source: str) -> int:
        """Mirror ``kb`` into the store as ``source`` (a robot id); replay what the store
        holds into ``kb`` first. Returns how many stored events were replayed."""
        if self.kb is not None:
            raise QueryError(f"store {self.url}: already attached to a KB (source {self.source!r})")
        if not isinstance(source, str) or not source:
            raise QueryError(f"store {self.url}: source: expected a robot id, got {source!r}")
        self._check_ontology(kb)
        self.kb, self.source = kb, source
        claims.clear_choosing(self._backend, source)  # a mark this source left when it was killed mid-claim
        state = kb._state  # noqa: SLF001 - the store is a part of the KB's package, like lookups and export
        with state.lock:
            body = "\n".join(rdf.individual_triples(individual) for individual in state.individuals.values())
            self._write(body)
            before = [(individual, event) for individual in state.individuals.values() for event in individual.events]
            replayed = self._pull(initial={rdf.event_iri(self._fields(i, e)) for i, e in before})
            for individual, event in before:  # what the KB knew before attaching and the store lacks
                self._mirror(individual, event)
            state.listeners.append(self._mirror)
        kb.store = self
        return replayed

    def _fields(self, individual: Individual, event: Event) -> dict[str, Any]:
        return rdf.event_fields(event, self.source, individual.cls)

    def _mirror(self, individual: Individual, event: Event) -> None:
        if self._replaying:
            return
        fields = self._fields(individual, event)
        node = rdf.event_iri(fields)
        if node in self._known:
            return
        self._known.add(node)
        self._seq += 1
        self._write(rdf.event_triples(node, fields, self._seq), self._seq)

    def _write(self, body: str, seq: int | None = None) -> None:
        """INSERT DATA ``body`` (and move this source's counter to ``seq``, in the same
        request); while the endpoint does not answer, keep it (and the gap)."""
        if not body:
            return
        text = rdf.PREFIXES + "INSERT DATA {\n" + body + "\n}"
        self._pending.append(text if seq is None else text + " ;\n" + rdf.counter_update(self.source, seq))
        self._flush()

    def _flush(self) -> bool:
        try:
            while self._pending:
                self._backend.update(self._pending[0])
                self._pending.pop(0)
                self.written += 1
        except StoreUnavailable as error:
            clock = self.kb._state.clock if self.kb is not None else 0.0  # noqa: SLF001
            if not self.gaps or self.gaps[-1].get("until") is not None:
                self.gaps.append({"from_s": clock, "until": None, "error": str(error)})
            self.gaps[-1]["waiting"] = len(self._pending)
            return False
        if self.gaps and self.gaps[-1].get("until") is None:
            self.gaps[-1]["until"] = self.kb._state.clock if self.kb is not None else 0.0  # noqa: SLF001
            self.gaps[-1]["waiting"] = 0
        return True

    # ------------------------------------------------------------- sync
    def sync(self) -> int:
        """Write what waited, then read the events other sources wrote since the last sync
        into the KB; how many were applied (0 while the endpoint does not answer)."""
        if self.kb is None:
            raise QueryError(f"store {self.url}: sync before attach; attach a KB first")
        if not self._flush():
            return 0
        try:
            with self.kb._state.lock:  # noqa: SLF001
                return self._pull()
        except StoreUnavailable as error:
            self.gaps.append({"from_s": self.kb._state.clock, "until": None, "error": str(error), "waiting": 0})  # noqa: SLF001
            return 0

    def _pull(self, initial: set[str] | None = None) -> int:
        """Apply every stored event not yet known, in time order; ``initial``: the IRIs of
        the KB's own events (already applied, so not replayed)."""
        known = (initial or set()) | self._known
        counters = {str(row["src"]): int(row["n"]) for row in self._backend.query(rdf.COUNTERS_QUERY)}
        ranges = [(source, self._watermarks.get(source, 0) + 1, last) for source, last in sorted(counters.items())
                  if last > self._watermarks.get(source, 0)]
        if not ranges:
            return 0
        fresh = sum(last - first + 1 for _, first, last in ranges)
        # a first read (or a long absence) scans the store once; a sync asks for its new keys
        where = rdf.feed_keys(ranges) if fresh <= FEED_BATCH else rdf.EVERY_EVENT
        rows = rdf.event_rows(self._backend.query(rdf.EVENTS_QUERY % where))
        applied = 0
        self._replaying = True
        try:
            for row in rows:
                source, seq = str(row["src"]), int(row["seq"])
                self.latest_time = max(self.latest_time or 0.0, float(row["t"]))
                self._watermarks[source] = max(self._watermarks.get(source, 0), seq)
                if source == self.source:
                    self._seq = max(self._seq, seq)
                if row["e"] in known:
                    self._known.add(row["e"])
                    continue
                event, cls, _ = rdf.row_event(row)
                self._known.add(row["e"])
                applied += self._apply(event, cls, source)
        finally:
            self._replaying = False
        return applied

    def _apply(self, event: Event, cls: str | None, source: str) -> int:
        """Tell the KB one stored event. This source's own events replay as they were;
        another robot's grasp makes the object's pose unknown here (it is in that robot's
        hand), its release with a pose is a perception there, its base is not in this world."""
        kb, own = self.kb, source == self.source
        kind, obj, time = event.kind, event.object, event.time
        try:
            if kind == "VisualObjectPerception":
                kb.perceive(obj, cls, event.pose, event.size, event.confidence or 1.0, time)
            elif kind == "BeliefRetraction" or (kind == "Grasping" and not own):
                kb.forget_pose(obj, time)
            elif kind == "Grasping":
                kb.grasped(obj, event.hand, time)
            elif kind == "Releasing" and own:
                kb.released(obj, event.hand, time, pose=event.pose)
            elif kind == "Releasing" and event.pose is not None:
                kb.perceive(obj, cls, event.pose, None, 1.0, time)
            elif kind == "HandOver":
                if obj in kb._state.individuals:  # noqa: SLF001
                    kb.remove_item(obj)
            elif kind == "BaseMotion" and own:
                kb.set_robot_base(event.pose, time, robot=obj)
            else:
                return 0
        except KnowplanError as error:  # an event this KB cannot hold (an unknown object, no size)
            self.gaps.append({"from_s": time, "until": time, "error": f"skipped {kind} of {obj!r} from {source}: {error}"})
            return 0
        return 1

    # ----------------------------------------------------------- claims
    def claim(self, item: str) -> str:
        """Claim ``item`` for this source unless another source holds it; returns who holds
        it. Race-free however robots' requests interleave (``kb.store_claims``)."""
        if self.kb is None:
            raise QueryError(f"store {self.url}: claim before attach; attach a KB first")
        return claims.claim(self._backend, item, self.source, url=self.url)

    def release_claim(self, item: str) -> None:
        """Drop this source's claim of ``item`` (another robot may then claim it)."""
        claims.release(self._backend, item, self.source)

    # ---------------------------------------------------------- queries
    def sparql(self, query: str, *, allow_service: bool = False) -> list[dict[str, Any]]:
        """Run a SELECT/ASK on the store (checked as ``kb.sparql`` checks it); ``kp:`` IRIs
        come back as local names."""
        from kb.sparql_guard import check_sparql

        check_sparql(query, allow_service=allow_service)
        text = query if "PREFIX kp:" in query else rdf.PREFIXES + query
        try:
            rows = self._backend.query(text)
        except (SyntaxError, ValueError) as error:
            raise QueryError(f"store {self.url}: SPARQL query failed: {error}") from None
        return [{name: rdf.local(value) if isinstance(value, str) else value for name, value in row.items()}
                for row in rows]

    def robots(self) -> list[dict[str, Any]]:
        """Every source's latest base pose (by time) and the items it has claimed: what the
        web page shows of all the robots sharing the store."""
        rows = self._backend.query(rdf.PREFIXES + """
SELECT ?src ?robot ?t ?x ?y ?yaw WHERE {
  ?e rdf:type kp:BaseMotion ; kpw:source ?src ; kp:objectActedOn ?robot ; kp:startTime ?t ; kp:eventOccursAt ?p .
  ?p kp:x ?x ; kp:y ?y ; kp:yaw ?yaw .
  FILTER NOT EXISTS { ?later rdf:type kp:BaseMotion ; kpw:source ?src ; kp:startTime ?u . FILTER(?u > ?t) }
} ORDER BY ?src""")
        robots: dict[str, dict[str, Any]] = {}
        for row in rows:
            robots[str(row["src"])] = {"source": str(row["src"]), "robot": rdf.local(row["robot"]), "time": row["t"],
                                       "x": row["x"], "y": row["y"], "yaw": row["yaw"], "claims": []}
        for item, holder in claims.holders(self._backend).items():
            robots.setdefault(holder, {"source": holder, "claims": []})["claims"].append(item)
        return list(robots.values())

    def count_events(self, source: str | None = None) -> int:
        where = f"?e kpw:source {rdf.string(source)} ." if source else "?e kpw:source ?s ."
        rows = self._backend.query(rdf.PREFIXES + f"SELECT (COUNT(DISTINCT ?e) AS ?n) WHERE {{ {where} }}")
        return int(rows[0]["n"])

    def bytes_on_disk(self) -> int | None:
        return self._backend.bytes_on_disk()

    def close(self) -> None:
        """Stop mirroring; what still waits for the endpoint is tried once more."""
        if self.kb is not None:
            self._flush()
            listeners = self.kb._state.listeners  # noqa: SLF001
            if self._mirror in listeners:
                listeners.remove(self._mirror)
            if self.kb.store is self:
                self.kb.store = None
        self._backend.close()

    def __enter__(self) -> "WorldStore":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def open_store(url: str | os.PathLike) -> WorldStore:
    """``WorldStore(url)``: ``StoreUnavailable`` naming the URL when it does not answer."""
    return WorldStore(url)
