"""The KB seen whole: relation pairs, the knowledge graph, SPARQL, a JSON snapshot.

A part of ``kb.knowledge_base.KnowledgeBase``: it reads the KB's ``WorldState`` under its
lock and asks the KB's relations through the ``ask`` it is given; the KB delegates its
export methods here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Iterable

from core.errors import QueryError
from kb.ontology import Ontology
from kb.prolog import Var
from kb.world import WorldState, pose_to_dict

#: Relations drawn as edges of the knowledge graph.
GRAPH_RELATIONS = ("on_physical", "grasped_by", "inside", "in_front_of", "occludes", "robot_at")


class KnowledgeExport:
    """Views of the whole KB for graphs, queries over RDF and execution reports.

    Parameters
    ----------
    state:
        The KB's world model (read only here).
    ontology:
        The KB's ontology (its triples go into the RDF graph).
    ask:
        The KB's ``ask(predicate, *args)``, which answers the relations.
    """

    def __init__(self, state: WorldState, ontology: Ontology, ask: Callable[..., list[dict[str, Any]]]):
        self.state = state
        self.ontology = ontology
        self.ask = ask
        self._rdf_cache: tuple[int, Any] | None = None  # (state version, rdflib graph)

    def relations(self, names: Iterable[str] = GRAPH_RELATIONS) -> dict[str, list[tuple[str, str]]]:
        """Current pairs of each binary relation (computed + told)."""
        result: dict[str, list[tuple[str, str]]] = {}
        with self.state.lock:
            for name in names:
                rows = self.ask(name, Var("A"), Var("B"))
                result[name] = sorted({(row["A"], row["B"]) for row in rows})
        return result

    def graph(self, *, relations: Iterable[str] = GRAPH_RELATIONS, include_classes: bool = False):
        """The knowledge graph (Figure 15) as a networkx MultiDiGraph; see ``kb.graph``."""
        from kb.graph import knowledge_graph

        with self.state.lock:
            return knowledge_graph(self.ontology, self.state, self.relations(relations), include_classes=include_classes)

    def graph_html(self, path: str | Path, **options: Any) -> Path:
        """Write the knowledge graph as an interactive vis-network HTML page (pyvis)."""
        from kb.graph import graph_html

        return graph_html(self.graph(**options), path)

    def sparql(self, query: str, *, allow_service: bool = False) -> list[dict[str, Any]]:
        """Run SPARQL over the ontology plus the individuals and current relations (prefix ``kp:``).

        The query stays local: SERVICE and FROM / FROM NAMED (which make rdflib fetch remote
        data) are refused with QueryError unless ``allow_service=True``; see ``kb.sparql_guard``."""
        from kb.graph import PROPERTY_OF, rdf_graph, sparql_rows
        from kb.sparql_guard import check_sparql

        check_sparql(query, allow_service=allow_service)
        with self.state.lock:
            version = self.state.version
            if self._rdf_cache is None or self._rdf_cache[0] != version:
                self._rdf_cache = (version, rdf_graph(self.ontology, self.state, self.relations(PROPERTY_OF)))
            graph = self._rdf_cache[1]
        try:
            return sparql_rows(graph, query)
        except QueryError:
            raise
        except Exception as error:  # rdflib evaluates lazily: errors can surface while rows are read
            raise QueryError(f"SPARQL query failed: {error}") from error

    def snapshot(self) -> dict[str, Any]:
        """JSON-able view of the current beliefs and relations (for execution reports)."""
        state = self.state
        with state.lock:
            objects = {}
            for individual in state.individuals.values():
                entry: dict[str, Any] = {"class": individual.cls}
                if individual.pose is not None:
                    entry.update(pose=pose_to_dict(individual.pose), size=list(individual.size or ()),
                                 levels=list(individual.levels))
                elif individual.id in state.beliefs:
                    belief = state.beliefs[individual.id]
                    entry.update(pose=pose_to_dict(belief.pose), size=list(belief.size),
                                 confidence=belief.confidence, time=belief.time)
                elif individual.size is not None:
                    entry["size"] = list(individual.size)
                if individual.stocked_at is not None:
                    entry["stocked_at"] = individual.stocked_at
                objects[individual.id] = entry
            for robot, (pose, stamp) in state.robot_base.items():
                objects[robot].update(pose=pose_to_dict(pose), time=stamp)
            hands = {hand: {"closed": s.closed, "opening": s.opening, "holding": s.holding} for hand, s in state.hands.items()}
            relations = {name: [list(pair) for pair in pairs] for name, pairs in self.relations().items()}
            relations["believed_at"] = sorted([row["O"], row["F"]] for row in self.ask("believed_at", "O", "F"))
            for name, arity in sorted(state.told.items()):
                rows = self.ask(name, *[Var(f"A{i}") for i in range(arity)])
                relations[name] = [[row[f"A{i}"] for i in range(arity)] for row in rows]
            return {"time": state.clock, "objects": objects, "hands": hands, "relations": relations}
