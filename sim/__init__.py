"""The simulator: scenes, PyBullet world, robot models, perception, execution, faults."""

from sim.execution import ExecutionResult, ExecutionStatus
from sim.faults import FaultConfig
from sim.perception import Detection, Perception
from sim.robots import ROBOT_MODELS, Robot
from sim.furniture import FURNITURE_BUILDERS
from sim.scene import Furniture, Item, Scene, available_scenes, load_scene
from sim.scene.classes import scene_roles
from sim.world import SimWorld

__all__ = [
    "Detection", "ExecutionResult", "ExecutionStatus", "FaultConfig", "FURNITURE_BUILDERS", "Furniture",
    "Item", "Perception", "ROBOT_MODELS", "Robot", "Scene", "SimWorld", "available_scenes", "load_scene", "scene_roles",
]
