"""The conceptual layer: the OWL ontology, loaded by a backend chosen by name.

Two loaders sit in ``ONTOLOGY_LOADERS`` (core.registry): ``owlready2`` (class
hierarchy from owlready2, optional HermiT consistency check) and ``rdflib``
(class hierarchy from the RDFS triples). Both give an ``Ontology``: the class
names, the subclass closure the Prolog rules use for ``instance_of/2``, and an
rdflib graph for SPARQL. owlready2 reads no Turtle, so the file is parsed with
rdflib once and handed over as N-Triples.
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

import rdflib
from rdflib.namespace import OWL, RDF, RDFS

from core.errors import BackendError, OntologyError
from core.paths import ONTOLOGY_DIR
from core.registry import Registry

DEFAULT_ONTOLOGY = ONTOLOGY_DIR / "knowplan.ttl"
NAMESPACE = "http://knowplan.org/ontology#"
KP = rdflib.Namespace(NAMESPACE)
#: What a furniture may be for (scene ``roles:``; ``kp:furnitureRole`` on a class).
FURNITURE_ROLES = ("home", "display", "storage")
CLASS_NAME = re.compile(r"^[A-Z][A-Za-z0-9]*$")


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

    def default_roles(self, cls: str) -> frozenset[str]:
        """Roles (``kp:furnitureRole``) the instances of ``cls`` take when a scene declares none."""
        return frozenset(str(role) for ancestor in self.ancestors(cls)
                         for role in self.graph.objects(KP[ancestor], KP.furnitureRole))


@dataclass(frozen=True)
class OntologyExtension:
    """What a scene adds to the ontology: extra Turtle files and classes under known ones.

    ``classes`` holds (class, parent) pairs, e.g. ``(("Yogurt", "Food"),)``.
    """

    files: tuple[Path, ...] = ()
    classes: tuple[tuple[str, str], ...] = ()

    @classmethod
    def of(cls, files: Sequence[str | Path] = (), classes: Mapping[str, str] | None = None) -> "OntologyExtension":
        return cls(tuple(Path(f) for f in files), tuple(sorted((classes or {}).items())))

    def apply(self, graph: rdflib.Graph) -> None:
        """Parse the files into ``graph``, then declare the classes (their parents must exist)."""
        for path in self.files:
            graph += _parse_turtle(path)
        known = {_local_name(c) for c in graph.subjects(RDF.type, OWL.Class)}
        for name, parent in self.classes:
            if not isinstance(name, str) or not CLASS_NAME.match(name):
                raise OntologyError(f"class {name!r}: expected a CamelCase class name like 'Yogurt'")
            if name in known:
                raise OntologyError(f"class {name!r} is already in the ontology; declare only new classes")
            if parent not in known and parent not in dict(self.classes):
                raise OntologyError(f"class {name!r}: unknown parent {parent!r}; expected a class of the ontology")
        for name, parent in self.classes:
            graph.add((KP[name], RDF.type, OWL.Class))
            graph.add((KP[name], RDFS.subClassOf, KP[parent]))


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


def _extended_graph(path: Path, extension: OntologyExtension | None) -> rdflib.Graph:
    graph = _parse_turtle(path)
    if extension is not None:
        extension.apply(graph)
    return graph


def _local_name(iri) -> str | None:
    text = str(iri)
    return text[len(NAMESPACE):] if text.startswith(NAMESPACE) else None


class RdflibLoader:
    """Class hierarchy read directly from rdfs:subClassOf triples."""

    name = "rdflib"

    def load(self, path: Path, *, reasoner: bool = False, extension: OntologyExtension | None = None) -> Ontology:
        if reasoner:
            raise BackendError("ontology loader 'rdflib' has no reasoner; use loader='owlready2' for HermiT")
        graph = _extended_graph(path, extension)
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

    def load(self, path: Path, *, reasoner: bool = False, extension: OntologyExtension | None = None) -> Ontology:
        import owlready2

        graph = _extended_graph(path, extension)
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


def load_ontology(path: str | Path | None = None, *, loader: str = "owlready2", reasoner: bool = False,
                  extension: OntologyExtension | None = None) -> Ontology:
    """Load ``path`` (default ``ontology/knowplan.ttl``) with the loader named ``loader``,
    plus what ``extension`` adds (a scene's Turtle files and declared classes)."""
    loader_class = ONTOLOGY_LOADERS.load(loader)
    return loader_class().load(Path(path) if path is not None else DEFAULT_ONTOLOGY, reasoner=reasoner,
                               extension=extension)
