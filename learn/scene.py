"""Scenes seen through point clouds: objects, their features and relations, as a graph.

``describe(objects, recognisers, params)`` runs the chosen feature and relation
recognisers (the paper's Algorithm 1, lines 4-6) and returns a ``SceneGraph``: a networkx
multigraph whose nodes are entities (objects top-level, features joined to their object by
a ``has`` edge) and whose other edges are relations. ``to_json`` is what the notebook
reads and the web page's knowledge-graph view draws.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import networkx as nx

from perception import Entity, PerceptionParams, Recognisers, recognise_features, recognise_relations
from perception.pipeline import Relation


@dataclass
class SceneGraph:
    """One scene's entities and relations; ``graph`` holds the same as a networkx MultiDiGraph."""

    objects: list[Entity]
    features: list[Entity]
    relations: list[Relation]
    graph: nx.MultiDiGraph
    seconds: dict = field(default_factory=dict)

    def entity(self, id: str) -> Entity:
        for entity in self.objects + self.features:
            if entity.id == id:
                return entity
        raise KeyError(id)

    def features_of(self, object_id: str, kind: str | None = None) -> list[Entity]:
        return [f for f in self.features if f.parent == object_id and (kind is None or f.type == kind)]

    def typed_relations(self) -> set[tuple[str, str, str, str, str]]:
        """(subject object, subject feature type, relation, object object, object feature type)."""
        result = set()
        for relation in self.relations:
            a, b = self.entity(relation.subject), self.entity(relation.object)
            result.add((a.parent, a.type, relation.type, b.parent, b.type))
        return result

    def to_json(self) -> dict:
        """Node-link JSON: nodes with type, parent, box; edges with their relation (``has`` for parts)."""
        return nx.node_link_data(self.graph, edges="links")


def describe(objects: list[Entity], recognisers: Recognisers, params: PerceptionParams = PerceptionParams()) -> SceneGraph:
    start = time.perf_counter()
    features = recognise_features(objects, recognisers, params)
    middle = time.perf_counter()
    relations = recognise_relations(features, recognisers, params)
    end = time.perf_counter()
    graph = nx.MultiDiGraph()
    for entity in objects + features:
        graph.add_node(entity.id, **entity.describe())
    for feature in features:
        graph.add_edge(feature.parent, feature.id, relation="has")
    for relation in relations:
        graph.add_edge(relation.subject, relation.object, relation=relation.type)
    return SceneGraph(objects, features, relations, graph, {"features": middle - start, "relations": end - middle})
