"""Building the parts an Engine wires together: the a-priori KB of a scene, the TMI over a
simulated world, and the checked fault and TMI options (kept apart from ``engine.py`` so the
Engine reads as the run loop; tests and benchmarks build rigs from these too)."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from core.errors import FaultConfigError, OptionError, shown
from kb.knowledge_base import KnowledgeBase
from motion import ArmPlanning
from sim import FaultConfig, SimWorld, scene_roles
from tmi.executor import TaskMotionExecutor
from tmi.params import TmiParams


def knowledge_from_scene(scene, robot, *, loader: str = "owlready2", required_roles: tuple[str, ...] = ()) -> KnowledgeBase:
    """A KB holding only what the scene declares known a priori (no item poses): its ontology
    extension, furniture with their roles (``sim.scene_roles``), items with their beliefs."""
    roles = scene_roles(scene, required=required_roles)
    kb = KnowledgeBase(loader=loader, extension=scene.ontology_extension())
    for furniture in scene.furniture:
        kb.add_furniture(furniture.id, furniture.cls, pose=furniture.world_from_furniture(), size=furniture.size,
                         levels=furniture.levels, roles=[role for role, ids in roles.items() if furniture.id in ids])
    for item in scene.items:
        kb.add_item(item.id, item.cls, size=item.size, mass=item.mass, believed_at=item.believed_at)
    kb.add_robot(scene.robot.id, hand=robot.hand_id, base_pose=robot.base_pose(), time=0.0)
    return kb


def tmi_for_world(world: SimWorld, kb, perception, *, motion: str = "RRTConnect", seed: int = 0,
                  shape_of: Callable[[str], str] | None = None, params: TmiParams | None = None,
                  library=None, skills=None) -> TaskMotionExecutor:
    """The TMI over a simulated world: OMPL motion planning in the world's PyBullet client,
    the world as executor and planning scene, its clock on the KB's events."""
    return TaskMotionExecutor(kb, world.robot, perception, world, motion=ArmPlanning(world.robot, world, planner=motion),
                              seed=seed, clock=lambda: world.time, shape_of=shape_of, params=params, library=library,
                              skills=skills)


def fault_config(faults: FaultConfig | dict | None, seed: int) -> FaultConfig:
    if faults is None:
        return FaultConfig(seed=seed)
    if isinstance(faults, FaultConfig):
        return faults
    fields = ", ".join(FaultConfig.__dataclass_fields__)
    if not isinstance(faults, dict):
        raise FaultConfigError(f"faults: expected a FaultConfig or a dict of its fields ({fields}), "
                               f"got {type(faults).__name__} {shown(faults)}")
    unknown = sorted(shown(key) for key in faults if key not in FaultConfig.__dataclass_fields__)
    if unknown:
        raise FaultConfigError(f"faults: unknown fields {', '.join(unknown)}; known: {fields}")
    return FaultConfig(**{"seed": seed, **faults})


def tmi_params_from(params: TmiParams | dict | str | Path | None) -> TmiParams:
    """The TMI's parameters: given, overrides of the defaults, or a YAML file of overrides."""
    if params is None or isinstance(params, TmiParams):
        return params or TmiParams()
    if isinstance(params, dict):
        return TmiParams.from_mapping(params, source="tmi_params")
    if not isinstance(params, (str, Path)) or not str(params).strip():
        raise OptionError(f"tmi_params: expected a TmiParams, a dict of overrides or a YAML file path, "
                          f"got {type(params).__name__} {shown(params)}")
    return TmiParams.from_yaml(params)


def class_sizes(scene) -> dict[str, tuple[float, float, float]]:
    """The a-priori size of each item class (perception completes half-seen cuboids with it)."""
    return {item.cls: tuple(item.size) for item in scene.items}
