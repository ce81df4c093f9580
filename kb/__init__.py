"""kb: the Knowledge Manager (ontology, world model, Prolog rules, query processor).

Also holds the shared basics every package builds on: ``kb.errors``, ``kb.registry``,
``kb.geometry`` and ``kb.paths``.
"""

from kb.errors import QueryError
from kb.geometry import Pose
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
