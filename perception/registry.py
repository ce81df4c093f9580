"""The recognisers by name (like the TMI's handlers): features and relations, each a plug-in.

``FEATURES`` and ``RELATIONS`` map a name to "module:function", imported on first use;
``Recognisers`` is a chosen set of them, e.g. ``Recognisers.all().without("peg")`` for the
paper's Table 4 ablation. An unknown name raises ``BackendError`` listing the known ones.
A new recogniser is one ``register`` call; nothing else changes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterable

from core.errors import BackendError
from core.registry import Registry

FEATURES = Registry("feature recogniser")
for _name in ("mass_center", "surface", "base", "hole", "peg"):
    FEATURES.register(_name, f"perception.features:{_name}")
RELATIONS = Registry("relation recogniser")
for _name in ("below", "above", "inside", "touching"):
    RELATIONS.register(_name, f"perception.relations:{_name}")
#: relation -> the relation that says the same with subject and object swapped
#: (``touching`` is its own); a new relation with a converse adds itself here
CONVERSES = {"below": "above", "above": "below", "touching": "touching"}
#: relations that order features by height: (relation, the subject is higher)
VERTICAL = {"above": True, "below": False}


@dataclass(frozen=True)
class Recognisers:
    """A selection of feature and relation recognisers by name."""

    features: tuple[str, ...]
    relations: tuple[str, ...]

    def __post_init__(self):
        for name in self.features:
            if name not in FEATURES.entries:
                raise BackendError(f"Unknown feature recogniser {name!r}; known: {', '.join(FEATURES.names())}")
        for name in self.relations:
            if name not in RELATIONS.entries:
                raise BackendError(f"Unknown relation recogniser {name!r}; known: {', '.join(RELATIONS.names())}")

    @staticmethod
    def all() -> "Recognisers":
        return Recognisers(tuple(FEATURES.names()), tuple(RELATIONS.names()))

    @staticmethod
    def named(names: Iterable[str]) -> "Recognisers":
        """The recognisers called ``names`` (features and relations mixed)."""
        names = list(names)
        unknown = [n for n in names if n not in FEATURES.entries and n not in RELATIONS.entries]
        if unknown:
            raise BackendError(f"Unknown recognisers {unknown}; known: {', '.join(FEATURES.names() + RELATIONS.names())}")
        return Recognisers(tuple(n for n in names if n in FEATURES.entries),
                           tuple(n for n in names if n in RELATIONS.entries))

    def without(self, *names: str) -> "Recognisers":
        """This selection with ``names`` switched off (an unknown name is an error)."""
        known = set(FEATURES.entries) | set(RELATIONS.entries)
        unknown = [n for n in names if n not in known]
        if unknown:
            raise BackendError(f"Unknown recognisers {unknown}; known: {', '.join(sorted(known))}")
        return Recognisers(tuple(n for n in self.features if n not in names),
                           tuple(n for n in self.relations if n not in names))

    def feature_functions(self) -> list[tuple[str, Callable]]:
        return [(name, FEATURES.load(name)) for name in self.features]

    def relation_functions(self) -> list[tuple[str, Callable]]:
        return [(name, RELATIONS.load(name)) for name in self.relations]
