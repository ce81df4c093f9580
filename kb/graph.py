"""Views of a KnowledgeBase: the knowledge graph (Figure 15) and its RDF form for SPARQL.

The graph is rebuilt from the current beliefs on every call, so after a grasp the
``on_physical`` edge of the object is gone and a ``grasped_by`` edge points to the hand.
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import TYPE_CHECKING, Any

import networkx as nx
import rdflib
from rdflib.namespace import RDF, XSD

from kb.ontology import KP

if TYPE_CHECKING:
    from kb.ontology import Ontology
    from kb.world import WorldState

#: Binary relation name -> its current pairs, as ``KnowledgeBase.relations`` answers them.
Relations = dict[str, list[tuple[str, str]]]

#: Prolog predicate -> ontology property (for RDF and edge labels like the paper's).
PROPERTY_OF = {
    "on_physical": "onPhysical",
    "in_front_of": "inFrontOf",
    "behind": "behind",
    "left_of": "leftOf",
    "right_of": "rightOf",
    "near": "near",
    "inside": "inside",
    "occludes": "occludes",
    "grasped_by": "graspedBy",
    "robot_at": "robotAt",
}
_COLOURS = {"Furniture": "#8fbc8f", "Item": "#f4a460", "Robot": "#87ceeb", "Hand": "#87ceeb"}


def _kind(ontology: "Ontology", cls: str) -> str:
    for kind in _COLOURS:
        if ontology.is_subclass(cls, kind):
            return kind
    return "SpatialThing"


def knowledge_graph(ontology: "Ontology", state: "WorldState", relations: Relations, *,
                    include_classes: bool = False) -> nx.MultiDiGraph:
    """Individuals as nodes (attributes: cls, kind, located), ``relations`` as keyed edges.
    The caller holds ``state.lock``."""
    graph = nx.MultiDiGraph()
    individuals = list(state.individuals.values())
    for individual in individuals:
        if not ontology.is_subclass(individual.cls, "SpatialThing"):
            continue
        cls = individual.cls
        graph.add_node(individual.id, cls=cls, kind=_kind(ontology, cls), located=state.pose_of(individual.id) is not None)
        if include_classes:
            graph.add_node(cls, kind="class")
            graph.add_edge(individual.id, cls, key="instance_of", label="type")
    for hand in individuals:
        if ontology.is_subclass(hand.cls, "Hand") and hand.robot is not None:
            graph.add_edge(hand.robot, hand.id, key="has_hand", label="hasHand")
    for name, pairs in relations.items():
        for a, b in pairs:
            for node in (a, b):
                if node not in graph:
                    graph.add_node(node, cls=None, kind="unknown", located=False)
            graph.add_edge(a, b, key=name, label=PROPERTY_OF.get(name, name))
    return graph


def graph_html(graph: nx.MultiDiGraph, path: str | Path) -> Path:
    """Write ``graph`` as a vis-network page through pyvis; returns the path."""
    from pyvis.network import Network

    path = Path(path)
    network = Network(height="600px", width="100%", directed=True, notebook=False, cdn_resources="remote")
    for node, data in graph.nodes(data=True):
        title = html.escape(f"{node}: {data.get('cls') or data.get('kind')}")
        network.add_node(node, label=node, title=title, color=_COLOURS.get(data.get("kind", ""), "#dddddd"))
    for a, b, key, data in graph.edges(keys=True, data=True):
        network.add_edge(a, b, label=data.get("label", key), title=key, arrows="to")
    path.parent.mkdir(parents=True, exist_ok=True)
    network.write_html(str(path), notebook=False, open_browser=False)
    return path


def rdf_graph(ontology: "Ontology", state: "WorldState", relations: Relations) -> rdflib.Graph:
    """Ontology triples + individuals (type, dimensions, mass, levels), perception events
    (VisualObjectPerception with objectActedOn, eventOccursAt -> Pose, startTime) and the
    ``relations`` that have an ontology property (``PROPERTY_OF``). The caller holds ``state.lock``."""
    graph = rdflib.Graph()
    graph.bind("kp", KP)
    for triple in ontology.graph:
        graph.add(triple)

    def literal(value: float) -> rdflib.Literal:
        return rdflib.Literal(float(value), datatype=XSD.double)

    for id, individual in state.individuals.items():
        node = KP[id]
        graph.add((node, RDF.type, KP[individual.cls]))
        if individual.size is not None:
            for prop, value in zip(("depthOfObject", "widthOfObject", "heightOfObject"), individual.size):
                graph.add((node, KP[prop], literal(value)))
        if individual.mass is not None:
            graph.add((node, KP.mass, literal(individual.mass)))
        for level in individual.levels:
            graph.add((node, KP.levelHeight, literal(level)))
        if individual.hand is not None:
            graph.add((node, KP.hasHand, KP[individual.hand]))
        for index, event in enumerate(individual.events):
            event_node = KP[f"{id}_event_{index}"]
            graph.add((event_node, RDF.type, KP[event.kind]))
            graph.add((event_node, KP.objectActedOn, node))
            graph.add((event_node, KP.startTime, literal(event.time)))
            if event.confidence is not None:
                graph.add((event_node, KP.confidence, literal(event.confidence)))
            if event.pose is not None:
                pose_node = KP[f"{id}_pose_{index}"]
                graph.add((pose_node, RDF.type, KP.Pose))
                for prop, value in zip(("x", "y", "z"), event.pose.position):
                    graph.add((pose_node, KP[prop], literal(value)))
                graph.add((pose_node, KP.yaw, literal(event.pose.yaw)))
                graph.add((event_node, KP.eventOccursAt, pose_node))
    for name, pairs in relations.items():
        if name not in PROPERTY_OF:
            continue
        for a, b in pairs:
            graph.add((KP[a], KP[PROPERTY_OF[name]], KP[b]))
    return graph


def _python_value(term: Any) -> Any:
    if term is None:
        return None
    if isinstance(term, rdflib.URIRef):
        text = str(term)
        return text[len(str(KP)):] if text.startswith(str(KP)) else text
    if isinstance(term, rdflib.Literal):
        return term.toPython()
    return str(term)


def sparql_rows(graph: rdflib.Graph, query: str) -> list[dict[str, Any]]:
    """SELECT rows as dicts (kp: IRIs shortened to local names); ASK as [{"ask": bool}]."""
    from core.errors import QueryError

    prefixes = "PREFIX kp: <http://knowplan.org/ontology#>\nPREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#>\n"
    try:
        result = graph.query(query if "PREFIX kp:" in query else prefixes + query)
    except Exception as error:  # pyparsing / rdflib errors of many types
        raise QueryError(f"SPARQL query failed: {error}") from error
    if result.type == "ASK":
        return [{"ask": bool(result.askAnswer)}]
    names = [str(v) for v in result.vars]
    return [{name: _python_value(row[name]) for name in names} for row in result]
