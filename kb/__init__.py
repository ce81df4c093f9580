"""kb: the Knowledge Manager (ontology, world model, Prolog rules, query processor).

What every layer shares (errors, registry, geometry, paths) is in ``core``.
"""

from core.errors import QueryError
from core.geometry import Pose
from kb.export import GRAPH_RELATIONS
from kb.knowledge_base import COMPUTED_PREDICATES, TOLD_PREDICATES, KnowledgeBase
from kb.query_args import Const
from kb.ontology import ONTOLOGY_LOADERS, Ontology, OntologyError, load_ontology
from kb.prolog import Var

__all__ = [
    "COMPUTED_PREDICATES",
    "Const",
    "GRAPH_RELATIONS",
    "KnowledgeBase",
    "ONTOLOGY_LOADERS",
    "Ontology",
    "OntologyError",
    "Pose",
    "QueryError",
    "TOLD_PREDICATES",
    "Var",
    "load_ontology",
]
