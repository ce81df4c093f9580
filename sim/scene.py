"""Declarative scene files (``domains/scenes/*.yaml``): models, loading, validation.

The format is documented in ``domains/scenes/README.md``. ``load_scene`` parses the
YAML, validates every field with pydantic and then checks the scene as a whole
(ids, placements, overlaps). Every problem raises ``SceneError`` naming the file,
the field path (``items[3].size``) and what was expected.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, PrivateAttr, ValidationError, field_validator, model_validator

from kb.errors import SceneError
from kb.geometry import Pose
from kb.ontology import FURNITURE_ROLES, OntologyExtension
from kb.paths import SCENES_DIR
from sim.scene_checks import TOLERANCE, semantic_problems
from sim.scene_classes import class_problems, scene_ontology

ROBOT_MODELS = ("mobile_panda", "fixed_panda")
ID_PATTERN = re.compile(r"^[a-z][a-z0-9_]*$")


# --------------------------------------------------------------- field types
def _numbers(value: Any, count: int, *, positive: bool, what: str) -> list[float]:
    """Parse a list of ``count`` numbers, with a message that shows what was given."""
    ok = isinstance(value, (list, tuple)) and len(value) == count and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value
    )
    if ok and positive:
        ok = all(v > 0 for v in value)
    if not ok:
        raise ValueError(f"expected {count} {'positive ' if positive else ''}{what}, got {value!r}")
    return [float(v) for v in value]


Size3 = Annotated[list[float], BeforeValidator(lambda v: _numbers(v, 3, positive=True, what="numbers"))]
Vec2 = Annotated[list[float], BeforeValidator(lambda v: _numbers(v, 2, positive=False, what="numbers"))]
Vec3 = Annotated[list[float], BeforeValidator(lambda v: _numbers(v, 3, positive=False, what="numbers"))]


def _colour(value: Any) -> list[float]:
    if isinstance(value, (list, tuple)) and len(value) == 3:
        value = [*value, 1.0]
    ok = isinstance(value, (list, tuple)) and len(value) == 4 and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and 0.0 <= v <= 1.0 for v in value
    )
    if not ok:
        raise ValueError(f"expected 3 or 4 numbers in [0, 1] (r, g, b[, a]), got {value!r}")
    return [float(v) for v in value]


Colour = Annotated[list[float], BeforeValidator(_colour)]


class Strict(BaseModel):
    """Unknown keys are errors: a typo must not silently drop a field."""

    model_config = ConfigDict(extra="forbid")


def _check_id(value: str) -> str:
    if not ID_PATTERN.match(value):
        raise ValueError(f"expected a snake_case id like 'coffee_can_1', got {value!r}")
    return value


# ------------------------------------------------------------------- models
class Pose2D(Strict):
    """A pose on the floor: position x, y and yaw (radians)."""

    x: float
    y: float
    yaw: float = 0.0


class FreePose(Strict):
    """An item pose given directly: centre of the item's cuboid and yaw."""

    x: float
    y: float
    z: float
    yaw: float = 0.0


class Furniture(Strict):
    """Shelf, counter, table or basket (or a subclass); pose at its floor centre, front = local +x face.

    ``roles``: what it is for (``home``, ``display``, ``storage``; ``sim.scene_classes``).
    ``kind``: the built class its ``cls`` descends from (``sim.furniture``), set on validation.
    """

    id: str
    cls: str
    roles: list[Literal[FURNITURE_ROLES]] = []  # type: ignore[valid-type]
    pose: Pose2D
    size: Size3 = Field(description="depth, width, height along local x, y, z")
    levels: list[float] = Field(description="world z of the support surfaces, lowest first")
    board: float = Field(0.02, gt=0, description="board (and side/back/wall) thickness")
    colour: Colour = [0.75, 0.6, 0.45, 1.0]

    @field_validator("id")
    @classmethod
    def _snake_id(cls, value: str) -> str:
        return _check_id(value)

    _kind: str = PrivateAttr("")

    @field_validator("levels")
    @classmethod
    def _levels_increasing(cls, value: list[float]) -> list[float]:
        if not value or any(v <= 0 for v in value) or any(b <= a for a, b in zip(value, value[1:])):
            raise ValueError(f"expected one or more increasing positive heights, got {value!r}")
        return value

    @model_validator(mode="after")
    def _levels_inside(self) -> "Furniture":
        if self.levels[-1] > self.size[2] + TOLERANCE:
            raise ValueError(f"levels: the highest level {self.levels[-1]} is above the height {self.size[2]}")
        return self

    @property
    def kind(self) -> str:
        """Shelf, Counter, Table or Basket: how it is built (its own class until validated)."""
        return self._kind or self.cls

    def set_kind(self, kind: str) -> None:
        self._kind = kind

    # ---- geometry helpers used by the world builder and the TMI
    def world_from_furniture(self) -> Pose:
        return Pose.from_xyz_yaw(self.pose.x, self.pose.y, 0.0, self.pose.yaw)

    def inner_extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the usable area in the furniture frame.

        Shelves lose their back board and their two sides, baskets all four walls;
        counters and tables use their whole top.
        """
        depth, width, _ = self.size
        t = self.board
        if self.kind == "Shelf":
            return (-depth / 2 + t, depth / 2, -width / 2 + t, width / 2 - t)
        if self.kind == "Basket":
            return (-depth / 2 + t, depth / 2 - t, -width / 2 + t, width / 2 - t)
        return (-depth / 2, depth / 2, -width / 2, width / 2)

    def clearance_above(self, level: int) -> float:
        """Free height above support ``level``: up to the next board or, on top, unbounded."""
        if self.kind == "Shelf":
            ceiling = self.levels[level + 1] if level + 1 < len(self.levels) else self.size[2]
            return ceiling - self.board - self.levels[level]
        return math.inf


class Placement(Strict):
    """An item standing on a furniture level, offset (furniture frame) from its centre."""

    on: str
    level: int = Field(0, ge=0)
    offset: Vec2 = [0.0, 0.0]
    yaw: float = 0.0


class Item(Strict):
    """A graspable object: a box or an upright cylinder (size = diameter, diameter, height)."""

    id: str
    cls: str
    shape: Literal["box", "cylinder"]
    size: Size3
    mass: float = Field(gt=0)
    colour: Colour = [0.8, 0.2, 0.2, 1.0]
    placement: Placement | None = None
    pose: FreePose | None = None
    believed_at: str | None = None

    @field_validator("id")
    @classmethod
    def _snake_id(cls, value: str) -> str:
        return _check_id(value)

    @model_validator(mode="after")
    def _one_location(self) -> "Item":
        if (self.placement is None) == (self.pose is None):
            raise ValueError("expected exactly one of 'placement' (on a furniture level) or 'pose' (free)")
        if self.shape == "cylinder" and abs(self.size[0] - self.size[1]) > TOLERANCE:
            raise ValueError(f"size: a cylinder needs [diameter, diameter, height], got {self.size}")
        if "believed_at" not in self.model_fields_set and self.placement is not None:
            self.believed_at = self.placement.on
        return self


class RobotSpec(Strict):
    model: str
    id: str = "robot_1"
    base: Pose2D

    @field_validator("model")
    @classmethod
    def _known_model(cls, value: str) -> str:
        if value not in ROBOT_MODELS:
            raise ValueError(f"expected a robot model, one of {', '.join(ROBOT_MODELS)}; got {value!r}")
        return value


class CameraSpec(Strict):
    """A fixed viewpoint for snapshots (not a sensor of the robot)."""

    eye: Vec3
    target: Vec3
    fov: float = Field(60.0, gt=0, lt=180)
    width: int = Field(640, gt=0)
    height: int = Field(480, gt=0)


class KnownAPriori(Strict):
    """Which facts the knowledge base receives before any perception."""

    furniture: list[str] = ["id", "cls", "pose", "size", "levels"]
    items: list[str] = ["id", "cls", "shape", "size", "mass", "believed_at"]
    perceived: list[str] = ["item poses"]


class ClassSpec(Strict):
    """A class the scene adds to the ontology, under a known one: ``Yogurt: {parent: Food}``."""

    parent: str


class Scene(Strict):
    """A whole scene. Build with ``load_scene``; the helpers resolve ids and placements.

    ``ontology``: extra Turtle files (relative to the scene file); ``classes``: new classes.
    """

    name: str
    description: str = ""
    ontology: list[str] = []
    classes: dict[str, ClassSpec] = {}
    known_a_priori: KnownAPriori = KnownAPriori()
    robot: RobotSpec
    cameras: dict[str, CameraSpec] = {}
    furniture: list[Furniture]
    items: list[Item] = []
    source: str = Field("<memory>", exclude=True)
    _base_dir: Path = PrivateAttr(Path("."))

    def ontology_extension(self) -> OntologyExtension:
        """What this scene adds to the ontology (files resolved against the scene's folder)."""
        files = [path if (path := Path(f)).is_absolute() else self._base_dir / path for f in self.ontology]
        return OntologyExtension.of(files, {name: spec.parent for name, spec in self.classes.items()})

    def furniture_by_id(self, furniture_id: str) -> Furniture:
        for furniture in self.furniture:
            if furniture.id == furniture_id:
                return furniture
        raise SceneError(f"Unknown furniture {furniture_id!r}; known: {', '.join(f.id for f in self.furniture)}")

    def item_by_id(self, item_id: str) -> Item:
        for item in self.items:
            if item.id == item_id:
                return item
        raise SceneError(f"Unknown item {item_id!r}; known: {', '.join(i.id for i in self.items)}")

    def item_world_pose(self, item: Item | str) -> Pose:
        """World pose of the item's cuboid centre, placement resolved through its furniture."""
        item = self.item_by_id(item) if isinstance(item, str) else item
        if item.pose is not None:
            return Pose.from_xyz_yaw(item.pose.x, item.pose.y, item.pose.z, item.pose.yaw)
        placement = item.placement
        furniture = self.furniture_by_id(placement.on)
        z = furniture.levels[placement.level] + item.size[2] / 2
        local = Pose.from_xyz_yaw(placement.offset[0], placement.offset[1], z, placement.yaw)
        return furniture.world_from_furniture().compose(local)

    def items_on(self, furniture_id: str, level: int | None = None) -> list[Item]:
        """Items placed (in the file) on a furniture, optionally on one level."""
        return [i for i in self.items if i.placement and i.placement.on == furniture_id
                and (level is None or i.placement.level == level)]


# ------------------------------------------------------------------ loading
class _Yaml12Loader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 booleans: ``on: display_1`` keeps the key ``"on"``."""


_Yaml12Loader.yaml_implicit_resolvers = {
    key: [(tag, regexp) for tag, regexp in resolvers if tag != "tag:yaml.org,2002:bool"]
    for key, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))


def available_scenes() -> list[str]:
    return sorted(path.stem for path in SCENES_DIR.glob("*.yaml"))


def resolve_scene_path(name_or_path: str | Path) -> Path:
    """A scene name (file stem under domains/scenes/) or a path to a YAML file."""
    candidate = Path(name_or_path)
    if candidate.suffix in (".yaml", ".yml") or candidate.exists():
        if not candidate.exists():
            raise SceneError(f"Scene file {str(candidate)!r} does not exist")
        return candidate
    path = SCENES_DIR / f"{name_or_path}.yaml"
    if not path.exists():
        raise SceneError(f"Unknown scene {str(name_or_path)!r}; available: {', '.join(available_scenes())}")
    return path


def load_scene(name_or_path: str | Path) -> Scene:
    """Load and validate a scene; raises ``SceneError`` naming file, field and expectation."""
    path = resolve_scene_path(name_or_path)
    try:
        data = yaml.load(path.read_text(), Loader=_Yaml12Loader)
    except yaml.YAMLError as error:
        raise SceneError(f"scene {path.name}: not valid YAML: {error}") from error
    return scene_from_dict(data, source=path.name, base_dir=path.parent)


def scene_from_dict(data: Any, *, source: str = "<memory>", base_dir: str | Path = ".") -> Scene:
    """Validate a parsed scene (fields, classes against the ontology, then the scene as a whole).

    ``base_dir``: where the scene's relative ``ontology`` files are.
    """
    if not isinstance(data, dict):
        raise SceneError(f"scene {source}: expected a mapping at the top level, got {type(data).__name__}")
    try:
        scene = Scene.model_validate(data)
    except ValidationError as error:
        raise SceneError(f"scene {source}: " + "; ".join(_describe(e) for e in error.errors())) from None
    scene.source = source
    scene._base_dir = Path(base_dir)
    problems = class_problems(scene, scene_ontology(scene)) or semantic_problems(scene)
    if problems:
        raise SceneError(f"scene {source}: " + "; ".join(problems))
    return scene


def _describe(error: dict) -> str:
    """One pydantic error as ``items[3].size: expected ..., got ...``."""
    path = ""
    for part in error["loc"]:
        path += f"[{part}]" if isinstance(part, int) else (f".{part}" if path else str(part))
    message = error["msg"].removeprefix("Value error, ")
    if "got" not in message and error["type"] not in ("missing",):
        message += f", got {error.get('input')!r}"
    return f"{path or '<top>'}: {message}"
