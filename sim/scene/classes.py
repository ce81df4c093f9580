"""A scene's classes and roles, checked against the ontology it loads (never a Python list).

The ontology is ``ontology/knowplan.ttl`` plus what the scene adds: Turtle files
(``ontology: [extra.ttl]``, relative to the scene file) and classes declared under
known ones (``classes: {Yogurt: {parent: Food}}``). Furniture classes must be
subclasses of ``Furniture`` with a builder (``sim.furniture``), item classes subclasses
of ``Item``. ``scene_roles`` resolves what each furniture is for: declared ``roles``
first, else the ``kp:furnitureRole`` of its class (a single Counter is the home).
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING

from core.errors import KnowplanError, SceneError, shown
from kb.ontology import FURNITURE_ROLES, Ontology, OntologyExtension, load_ontology
from sim.furniture import builder_kind

if TYPE_CHECKING:
    from sim.scene import Scene


@lru_cache(maxsize=64)
def extended_ontology(extension: OntologyExtension) -> Ontology:
    """The default ontology plus ``extension`` (cached: scenes share it)."""
    return load_ontology(loader="rdflib", extension=extension)


def scene_ontology(scene: "Scene") -> Ontology:
    """The ontology the scene's classes are checked against; its errors as ``SceneError``."""
    for name in scene.classes:  # a cycle among declared classes would have no root
        seen, current = {name}, scene.classes[name].parent
        while current in scene.classes:
            if current in seen:
                raise SceneError(f"scene {scene.source}: classes.{name if len(name) <= 40 else shown(name, 40)}: its parents lead back to "
                                 f"itself; expected parents ending in a class of the ontology")
            seen.add(current)
            current = scene.classes[current].parent
    try:
        return extended_ontology(scene.ontology_extension())
    except KnowplanError as error:
        raise SceneError(f"scene {scene.source}: ontology/classes: {error}") from None


def class_problems(scene: "Scene", ontology: Ontology) -> list[str]:
    """Unknown or misplaced classes; sets each furniture's builder kind on the way."""
    problems = []
    for index, furniture in enumerate(scene.furniture):
        problem = _class_problem(f"furniture[{index}].cls", furniture.cls, "Furniture", ontology)
        if problem is None:
            try:
                furniture.set_kind(builder_kind(furniture.cls, ontology.ancestors(furniture.cls)))
            except SceneError as error:
                problem = f"furniture[{index}].cls: {error}"
        problems += [problem] if problem else []
    for index, item in enumerate(scene.items):
        problem = _class_problem(f"items[{index}].cls", item.cls, "Item", ontology)
        problems += [problem] if problem else []
    return problems


def _class_problem(path: str, cls: str, base: str, ontology: Ontology) -> str | None:
    if cls in ontology.parents and ontology.is_subclass(cls, base):
        return None
    known = ", ".join(c for c in ontology.subclasses(base) if c != base)
    what = "unknown class" if cls not in ontology.parents else f"class {cls!r} is not a {base}; got"
    article = "an" if base[0] in "AEIOU" else "a"
    return (f"{path}: expected {article} {base.lower()} class of the ontology ({known}) or one declared under "
            f"`classes:`; {what} {cls!r}")


def scene_roles(scene: "Scene", required: tuple[str, ...] = ("home",)) -> dict[str, list[str]]:
    """Role -> furniture ids: declared roles, else the ontology's default for the class.

    Raises ``SceneError`` naming the furniture and the role to declare when a
    ``required`` role has no furniture, or the home is ambiguous.
    """
    ontology = scene_ontology(scene)
    roles = {}
    for role in FURNITURE_ROLES:
        declared = [f.id for f in scene.furniture if role in f.roles]
        roles[role] = declared or [f.id for f in scene.furniture if role in ontology.default_roles(f.cls)]
    homes = roles["home"]
    if len(homes) > 1:
        raise SceneError(f"scene {scene.source}: furniture {', '.join(homes)} could each be the home (where "
                         f"orders go and the robot returns); declare `roles: [home]` on one of them")
    for role in required:
        if not roles[role]:
            raise SceneError(f"scene {scene.source}: no furniture has the role {role!r}; declare `roles: [{role}]` "
                             f"on one of {', '.join(f.id for f in scene.furniture)}")
    return roles
