"""Running the chosen recognisers over objects (features) and over feature pairs (relations)."""

from __future__ import annotations

from dataclasses import dataclass

from perception.entity import Entity
from perception.params import PerceptionParams
from perception.registry import Recognisers


@dataclass(frozen=True)
class Relation:
    """``subject`` ``type`` ``object``, e.g. o1.base0 touching o0.surface0 (entity ids)."""

    type: str
    subject: str
    object: str


def recognise_features(objects: list[Entity], recognisers: Recognisers,
                       params: PerceptionParams = PerceptionParams()) -> list[Entity]:
    """Every feature the chosen recognisers find on each object, in a fixed order."""
    features = []
    for obj in objects:
        for _, recognise in recognisers.feature_functions():
            features.extend(recognise(obj, params))
    return features


def recognise_relations(features: list[Entity], recognisers: Recognisers,
                        params: PerceptionParams = PerceptionParams()) -> list[Relation]:
    """Each chosen relation between features of different objects (both orders)."""
    relations = []
    functions = recognisers.relation_functions()
    for a in features:
        for b in features:
            if a.parent == b.parent:
                continue
            for name, relate in functions:
                if relate(a, b, params):
                    relations.append(Relation(name, a.id, b.id))
    return relations
