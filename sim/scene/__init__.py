"""Declarative scene files: the models (``model``), field types (``fields``), safe reading
(``reader``), whole-scene checks (``checks``) and classes against the ontology (``classes``)."""

from sim.scene.model import (MAX_ITEMS, Furniture, Item, Scene, available_scenes, load_scene,
                             resolve_scene_path, scene_from_dict)

__all__ = ["MAX_ITEMS", "Furniture", "Item", "Scene", "available_scenes", "load_scene", "resolve_scene_path",
           "scene_from_dict"]
