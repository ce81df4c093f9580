"""RDF text and backends of the shared world-model store (``kb.store``).

Terms (IRIs percent-escaped, literals escaped), the triples of an event and of an
individual in the ontology's vocabulary, and the two backends: an embedded Oxigraph
store on disk (``pyoxigraph``) and any SPARQL 1.1 endpoint over HTTP (``httpx``).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import quote, unquote

from core.errors import StoreMismatch, StoreUnavailable
from core.geometry import Pose
from kb.world import Event, Individual

if TYPE_CHECKING:
    from kb.knowledge_base import KnowledgeBase

FORMAT_VERSION = 2  # 2: claims are tickets (kb.store_claims), not kpw:claimedBy
KP = "http://knowplan.org/ontology#"
KPW = "http://knowplan.org/world#"      # the store's own bookkeeping (source, sequence, stamp)
STAMP = "urn:knowplan:store"
PREFIXES = (f"PREFIX kp: <{KP}>\nPREFIX kpw: <{KPW}>\n"
            "PREFIX xsd: <http://www.w3.org/2001/XMLSchema#>\n"
            "PREFIX rdf: <http://www.w3.org/1999/02/22-rdf-syntax-ns#>\n")
_SIZE = ("depthOfObject", "widthOfObject", "heightOfObject")
#: an HTTP endpoint must answer within this (a safety net: the store's work is tiny)
HTTP_TIMEOUT_S = 5.0


# ---------------------------------------------------------------- terms
def iri(name: str) -> str:
    """``kp:`` IRI of an id or class, percent-escaped (an id with '>' or a space stays one IRI)."""
    return f"<{KP}{quote(name, safe='')}>"


def local(value: str) -> str:
    return unquote(value[len(KP):]) if value.startswith(KP) else value


def string(text: str) -> str:
    """A SPARQL string literal: backslash, quote and line breaks escaped."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\r", "\\r")
    return f'"{escaped}"'


def double(value: float) -> str:
    value = float(value)
    if not math.isfinite(value):
        raise StoreMismatch(f"store: expected a finite number, got {value!r}")
    return f'"{value!r}"^^xsd:double'


# -------------------------------------------------------------- backends
class _Embedded:
    """An Oxigraph store on disk in this process."""

    def __init__(self, path: Path):
        import pyoxigraph

        try:
            self.store = pyoxigraph.Store(str(path))
        except OSError as error:
            raise StoreUnavailable(f"store {path}: cannot be opened ({error}); an embedded store is one process's: "
                                   "share it through a SPARQL endpoint (oxigraph serve)") from None
        self.path = path

    def query(self, text: str) -> list[dict[str, Any]]:
        solutions = self.store.query(text)
        names = [variable.value for variable in solutions.variables]
        return [{name: _term_value(solution[name]) for name in names} for solution in solutions]

    def update(self, text: str) -> None:
        self.store.update(text)

    def bytes_on_disk(self) -> int:
        return sum(f.stat().st_size for f in self.path.rglob("*") if f.is_file())

    def close(self) -> None:
        self.store.flush()
        del self.store


class _Http:
    """A SPARQL 1.1 endpoint: ``URL/query`` and ``URL/update``."""

    def __init__(self, url: str):
        import httpx

        self.url = url.rstrip("/")
        self.client = httpx.Client(timeout=HTTP_TIMEOUT_S)
        self._errors = (httpx.TransportError, httpx.HTTPStatusError)

    def _post(self, endpoint: str, text: str, kind: str, accept: str):
        try:
            response = self.client.post(f"{self.url}/{endpoint}", content=text.encode(),
                                        headers={"Content-Type": kind, "Accept": accept})
            response.raise_for_status()
        except self._errors as error:
            raise StoreUnavailable(f"SPARQL endpoint {self.url}/{endpoint} does not answer: "
                                   f"{type(error).__name__}: {error}") from None
        return response

    def query(self, text: str) -> list[dict[str, Any]]:
        answer = self._post("query", text, "application/sparql-query", "application/sparql-results+json").json()
        if "boolean" in answer:
            return [{"ask": answer["boolean"]}]
        names = answer["head"]["vars"]
        return [{name: _json_value(row.get(name)) for name in names} for row in answer["results"]["bindings"]]

    def update(self, text: str) -> None:
        self._post("update", text, "application/sparql-update", "*/*")

    def bytes_on_disk(self) -> int | None:
        return None

    def close(self) -> None:
        self.client.close()


def _number(text: str, datatype: str) -> Any:
    if datatype.endswith(("#double", "#float", "#decimal")):
        return float(text)
    if datatype.endswith(("#integer", "#int", "#long")):
        return int(text)
    return text


def _term_value(term: Any) -> Any:
    if term is None:
        return None
    datatype = getattr(term, "datatype", None)
    return _number(term.value, datatype.value) if datatype is not None else term.value


def _json_value(binding: dict | None) -> Any:
    if binding is None:
        return None
    return _number(binding["value"], binding.get("datatype", "")) if binding["type"] == "literal" else binding["value"]


def open_backend(url: str | os.PathLike):
    """The backend of ``url``: HTTP(S) endpoint or embedded Oxigraph directory."""
    text = os.fspath(url)
    if text.startswith(("http://", "https://")):
        return _Http(text)
    path = Path(text.removeprefix("oxigraph:").removeprefix("file:"))
    return _Embedded(path)


# ------------------------------------------------------------ event text
def event_fields(event: Event, source: str, cls: str | None) -> dict[str, Any]:
    """What identifies an event in the store (its IRI is a hash of this)."""
    fields = event.to_dict()
    fields.pop("pose", None)
    if event.pose is not None:
        fields["pose"] = [*map(float, event.pose.position), *map(float, event.pose.orientation)]
    fields.update(source=source, cls=cls)
    return fields


def event_iri(fields: dict[str, Any]) -> str:
    digest = hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()[:24]
    return f"urn:knowplan:event:{digest}"


def event_triples(node: str, fields: dict[str, Any], seq: int) -> str:
    """Turtle-like triples (for INSERT DATA) of one event in the ontology's vocabulary."""
    lines = [f"<{node}> rdf:type {iri(fields['type'])} ; kp:objectActedOn {iri(fields['object'])} ; "
             f"kp:startTime {double(fields['time'])} ; kpw:source {string(fields['source'])} ; kpw:seq {int(seq)} .",
             f"{seq_iri(fields['source'], seq)} kpw:event <{node}> ."]
    if fields.get("cls"):
        lines.append(f"<{node}> kpw:objectClass {iri(fields['cls'])} .")
    if fields.get("confidence") is not None:
        lines.append(f"<{node}> kp:confidence {double(fields['confidence'])} .")
    if fields.get("hand"):
        lines.append(f"<{node}> kpw:hand {iri(fields['hand'])} .")
    for prop, value in zip(_SIZE, fields.get("size") or ()):
        lines.append(f"<{node}> kp:{prop} {double(value)} .")
    pose = fields.get("pose")
    if pose is not None:
        x, y, z, qx, qy, qz, qw = pose
        quaternion = " ".join(repr(float(v)) for v in (qx, qy, qz, qw))
        lines.append(f"<{node}> kp:eventOccursAt <{node}:pose> . <{node}:pose> rdf:type kp:Pose ; "
                     f"kp:x {double(x)} ; kp:y {double(y)} ; kp:z {double(z)} ; "
                     f"kp:yaw {double(Pose((x, y, z), (qx, qy, qz, qw)).yaw)} ; kp:quaternion {string(quaternion)} .")
    return "\n".join(lines)


def individual_triples(individual: Individual) -> str:
    node = iri(individual.id)
    lines = [f"{node} rdf:type {iri(individual.cls)} ."]
    for prop, value in zip(_SIZE, individual.size or ()):
        lines.append(f"{node} kp:{prop} {double(value)} .")
    if individual.mass is not None:
        lines.append(f"{node} kp:mass {double(individual.mass)} .")
    lines.extend(f"{node} kp:levelHeight {double(level)} ." for level in individual.levels)
    if individual.hand is not None:
        lines.append(f"{node} kp:hasHand {iri(individual.hand)} .")
    return "\n".join(lines)


#: every triple of the chosen events and of their poses: (?e, subject, predicate, object).
#: Asked this way (not one row an event with OPTIONALs, which Oxigraph evaluates over the
#: whole store) a sync costs the new events' look-ups, whatever the store's size.
EVENTS_QUERY = PREFIXES + """
SELECT ?e ?s ?p ?o WHERE { %s
  { ?e ?p ?o BIND(?e AS ?s) } UNION { ?e kp:eventOccursAt ?s . ?s ?p ?o }
}"""
#: the EVENTS_QUERY restriction of a first read: every event
EVERY_EVENT = "?e kpw:seq ?any ."
_FIELD = {f"{KPW}source": "src", f"{KPW}seq": "seq", f"{KPW}objectClass": "cls", f"{KPW}hand": "hand",
          f"{KP}objectActedOn": "obj", f"{KP}startTime": "t", f"{KP}confidence": "conf",
          f"{KP}depthOfObject": "sx", f"{KP}widthOfObject": "sy", f"{KP}heightOfObject": "sz",
          f"{KP}x": "x", f"{KP}y": "y", f"{KP}z": "z", f"{KP}quaternion": "q",
          "http://www.w3.org/1999/02/22-rdf-syntax-ns#type": "kind"}


def event_rows(triples: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """EVENTS_QUERY answers -> one dict an event (``e``, ``kind``, ``obj``, ``t``, ``src``,
    ``seq``, ...), in time order (ties: source, then its sequence)."""
    events: dict[str, dict[str, Any]] = {}
    for triple in triples:
        row = events.setdefault(triple["e"], {"e": triple["e"]})
        field = _FIELD.get(triple["p"])
        if field is not None and not (field == "kind" and triple["s"] != triple["e"]):
            row[field] = triple["o"]
    complete = [row for row in events.values() if {"kind", "obj", "t", "src", "seq"} <= row.keys()]
    return sorted(complete, key=lambda row: (float(row["t"]), str(row["src"]), int(row["seq"])))


def source_iri(source: str) -> str:
    return f"<urn:knowplan:source:{quote(source, safe='')}>"


def seq_iri(source: str, seq: int) -> str:
    """The change-feed key of a source's ``seq``-th event: a reader that knows how far it
    read asks for exactly the keys after that (indexed look-ups, not a scan of the store)."""
    return f"<urn:knowplan:seq:{quote(source, safe='')}:{int(seq)}>"


def counter_update(source: str, seq: int) -> str:
    """The update (run in the same request as the event's insert) that moves a source's
    highest sequence number to ``seq``."""
    node = source_iri(source)
    return (f"DELETE WHERE {{ {node} kpw:lastSeq ?old }} ;\n"
            f"INSERT DATA {{ {node} kpw:lastSeq {int(seq)} ; kpw:sourceName {string(source)} }}")


COUNTERS_QUERY = PREFIXES + "SELECT ?src ?n WHERE { ?s kpw:lastSeq ?n ; kpw:sourceName ?src }"


def feed_keys(ranges: list[tuple[str, int, int]]) -> str:
    """The EVENTS_QUERY restriction to the events (source, first..last) of the feed."""
    keys = " ".join(seq_iri(source, n) for source, first, last in ranges for n in range(first, last + 1))
    return f"VALUES ?k {{ {keys} }} ?k kpw:event ?e ."


def row_event(row: dict[str, Any]) -> tuple[Event, str | None, str]:
    """(event, its object's class, its source) of one EVENTS_QUERY row."""
    pose = None
    if row.get("x") is not None:
        quaternion = tuple(float(v) for v in str(row["q"]).split())
        pose = Pose((float(row["x"]), float(row["y"]), float(row["z"])), quaternion)  # type: ignore[arg-type]
    size = (float(row["sx"]), float(row["sy"]), float(row["sz"])) if row.get("sx") is not None else None
    event = Event(local(row["kind"]), local(row["obj"]), float(row["t"]), pose=pose, size=size,
                  confidence=None if row.get("conf") is None else float(row["conf"]),
                  hand=local(row["hand"]) if row.get("hand") else None)
    return event, (local(row["cls"]) if row.get("cls") else None), str(row["src"])


def ontology_digest(kb: "KnowledgeBase") -> str:
    """The vocabulary a store was written with: every class and its parents."""
    parents = sorted((cls, sorted(ps)) for cls, ps in kb.ontology.parents.items())
    return hashlib.sha256(json.dumps(parents).encode()).hexdigest()[:16]
