"""The simulator: scenes, PyBullet world, robot models, perception, execution, faults."""

from sim.robots import Robot
from sim.scene import Furniture, Item, Scene, load_scene

__all__ = ["Furniture", "Item", "Robot", "Scene", "load_scene"]
