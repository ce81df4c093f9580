"""The conceptual layer: the OWL ontology, loaded by a backend chosen by name.

Two loaders sit in ``ONTOLOGY_LOADERS`` (kb.registry): ``owlready2`` (class
hierarchy from owlready2, optional HermiT consistency check) and ``rdflib``
(class hierarchy from the RDFS triples). Both give an ``Ontology``: the class
names, the subclass closure the Prolog rules use for ``instance_of/2``, and an
rdflib graph for SPARQL. owlready2 reads no Turtle, so the file is parsed with
rdflib once and handed over as N-Triples.
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field
from pathlib import Path

import rdflib
from rdflib.namespace import OWL, RDF, RDFS

from kb.errors import BackendError, KnowplanError
from kb.paths import ONTOLOGY_DIR
from kb.registry import Registry

DEFAULT_ONTOLOGY = ONTOLOGY_DIR / "knowplan.ttl"
NAMESPACE = "http://knowplan.org/ontology#"
KP = rdflib.Namespace(NAMESPACE)


class OntologyError(KnowplanError, ValueError):
    """The ontology file is missing, unreadable or inconsistent."""


@dataclass
class Ontology:
    """Class hierarchy + RDF graph of one loaded ontology."""

    path: Path
    loader: str
    parents: dict[str, set[str]]
    graph: rdflib.Graph
    consistent: bool | None = None
    _closure: dict[str, frozenset[str]] = field(default_factory=dict, repr=False)

    @property
    def classes(self) -> list[str]:
        return sorted(self.parents)

    def ancestors(self, cls: str) -> frozenset[str]:
        """``cls`` and every class it is a subclass of (reflexive-transitive closure)."""
        if cls not in self.parents:
            raise OntologyError(f"Unknown class {cls!r}; known: {', '.join(self.classes)}")
        cached = self._closure.get(cls)
        if cached is None:
            seen, todo = {cls}, [cls]
            while todo:
                for parent in self.parents.get(todo.pop(), ()):
                    if parent not in seen:
                        seen.add(parent)
                        todo.append(parent)
            cached = self._closure[cls] = frozenset(seen)
        return cached

    def is_subclass(self, cls: str, of: str) -> bool:
        return of in self.ancestors(cls)

    def subclasses(self, cls: str) -> list[str]:
        """Every class whose closure contains ``cls`` (including itself)."""
        return sorted(c for c in self.parents if cls in self.ancestors(c))

    def closure_pairs(self) -> list[tuple[str, str]]:
        """(class, ancestor) pairs for the Prolog ``isa/2`` facts."""
        return [(cls, ancestor) for cls in self.classes for ancestor in sorted(self.ancestors(cls))]

    def iri(self, name: str) -> rdflib.URIRef:
        return KP[name]


def _parse_turtle(path: Path) -> rdflib.Graph:
    if not path.is_file():
        raise OntologyError(f"Ontology file {path} does not exist; expected a Turtle file such as {DEFAULT_ONTOLOGY}")
    graph = rdflib.Graph()
    try:
        graph.parse(path, format="turtle")
    except Exception as error:  # rdflib raises several parser-specific types
        raise OntologyError(f"Ontology file {path}: not valid Turtle: {error}") from error
    graph.bind("kp", KP)
    return graph


def _local_name(iri) -> str | None:
    text = str(iri)
    return text[len(NAMESPACE):] if text.startswith(NAMESPACE) else None


class RdflibLoader:
    """Class hierarchy read directly from rdfs:subClassOf triples."""

    name = "rdflib"

    def load(self, path: Path, *, reasoner: bool = False) -> Ontology:
        if reasoner:
            raise BackendError("ontology loader 'rdflib' has no reasoner; use loader='owlready2' for HermiT")
        graph = _parse_turtle(path)
        parents: dict[str, set[str]] = {}
        for cls in graph.subjects(RDF.type, OWL.Class):
            name = _local_name(cls)
            if name is not None:
                parents.setdefault(name, set())
        for child, parent in graph.subject_objects(RDFS.subClassOf):
            child_name, parent_name = _local_name(child), _local_name(parent)
            if child_name and parent_name:
                parents.setdefault(child_name, set()).add(parent_name)
                parents.setdefault(parent_name, set())
        return Ontology(path, self.name, parents, graph)


class Owlready2Loader:
    """Class hierarchy from owlready2; ``reasoner=True`` runs HermiT (needs Java)."""

    name = "owlready2"

    def load(self, path: Path, *, reasoner: bool = False) -> Ontology:
        import owlready2

        graph = _parse_turtle(path)
        world = owlready2.World()
        data = graph.serialize(format="nt", encoding="utf-8")
        ontology = world.get_ontology(NAMESPACE.rstrip("#")).load(fileobj=io.BytesIO(data), format="ntriples")
        parents: dict[str, set[str]] = {}
        for cls in ontology.classes():
            name = _local_name(cls.iri)
            if name is None:
                continue
            parents[name] = {
                parent_name for parent in cls.is_a if (parent_name := _local_name(getattr(parent, "iri", ""))) is not None
            }
        consistent = self._check_consistency(world, path) if reasoner else None
        return Ontology(path, self.name, parents, graph, consistent=consistent)

    @staticmethod
    def _check_consistency(world, path: Path) -> bool:
        import owlready2

        try:
            with world.get_ontology(NAMESPACE.rstrip("#")):
                owlready2.sync_reasoner_hermit(world, infer_property_values=False, debug=0)
        except owlready2.OwlReadyInconsistentOntologyError as error:
            raise OntologyError(f"Ontology {path} is inconsistent (HermiT): {error}") from error
        except (OSError, owlready2.OwlReadyJavaError) as error:
            raise BackendError(f"HermiT could not run on {path} (is Java installed?): {error}") from error
        return True


ONTOLOGY_LOADERS = Registry(
    "ontology loader",
    {"owlready2": "kb.ontology:Owlready2Loader", "rdflib": "kb.ontology:RdflibLoader"},
    ["owlready2", "rdflib"],
)


def load_ontology(path: str | Path | None = None, *, loader: str = "owlready2", reasoner: bool = False) -> Ontology:
    """Load ``path`` (default ``ontology/knowplan.ttl``) with the loader named ``loader``."""
    loader_class = ONTOLOGY_LOADERS.load(loader)
    return loader_class().load(Path(path) if path is not None else DEFAULT_ONTOLOGY, reasoner=reasoner)
