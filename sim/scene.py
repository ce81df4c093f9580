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

import numpy as np
import yaml
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, field_validator, model_validator

from kb.errors import SceneError
from kb.geometry import Pose
from kb.paths import SCENES_DIR

#: Ontology classes the scene may use (ontology/: furniture and grocery item classes).
FURNITURE_CLASSES = ("Shelf", "Counter", "Table", "Basket")
ITEM_CLASSES = (
    "CoffeeCan", "CookieBox", "SnackCan", "JuiceBottle", "Mug", "CerealBox", "TeaBox",
    "SodaCan", "WaterBottle", "ChipsTube", "SoupCan", "MilkCarton", "Apple", "Banana", "Bowl",
)
ROBOT_MODELS = ("mobile_panda", "fixed_panda")
ID_PATTERN = re.compile(r"^[a-z][a-z0-9_]*$")
#: Tolerance of the overlap and containment checks (metres).
TOLERANCE = 1e-3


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
    """Shelf, counter, table or basket; pose at its floor centre, front = local +x face."""

    id: str
    cls: str
    pose: Pose2D
    size: Size3 = Field(description="depth, width, height along local x, y, z")
    levels: list[float] = Field(description="world z of the support surfaces, lowest first")
    board: float = Field(0.02, gt=0, description="board (and side/back/wall) thickness")
    colour: Colour = [0.75, 0.6, 0.45, 1.0]

    @field_validator("id")
    @classmethod
    def _snake_id(cls, value: str) -> str:
        return _check_id(value)

    @field_validator("cls")
    @classmethod
    def _known_class(cls, value: str) -> str:
        if value not in FURNITURE_CLASSES:
            raise ValueError(f"expected a furniture class, one of {', '.join(FURNITURE_CLASSES)}; got {value!r}")
        return value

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
        if self.cls == "Shelf":
            return (-depth / 2 + t, depth / 2, -width / 2 + t, width / 2 - t)
        if self.cls == "Basket":
            return (-depth / 2 + t, depth / 2 - t, -width / 2 + t, width / 2 - t)
        return (-depth / 2, depth / 2, -width / 2, width / 2)

    def clearance_above(self, level: int) -> float:
        """Free height above support ``level``: up to the next board or, on top, unbounded."""
        if self.cls == "Shelf":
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

    @field_validator("cls")
    @classmethod
    def _known_class(cls, value: str) -> str:
        if value not in ITEM_CLASSES:
            raise ValueError(f"expected an item class, one of {', '.join(ITEM_CLASSES)}; got {value!r}")
        return value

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


class Scene(Strict):
    """A whole scene. Build with ``load_scene``; the helpers resolve ids and placements."""

    name: str
    description: str = ""
    known_a_priori: KnownAPriori = KnownAPriori()
    robot: RobotSpec
    cameras: dict[str, CameraSpec] = {}
    furniture: list[Furniture]
    items: list[Item] = []
    source: str = Field("<memory>", exclude=True)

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
    return scene_from_dict(data, source=path.name)


def scene_from_dict(data: Any, *, source: str = "<memory>") -> Scene:
    """Validate a parsed scene (fields, then the scene as a whole)."""
    if not isinstance(data, dict):
        raise SceneError(f"scene {source}: expected a mapping at the top level, got {type(data).__name__}")
    try:
        scene = Scene.model_validate(data)
    except ValidationError as error:
        raise SceneError(f"scene {source}: " + "; ".join(_describe(e) for e in error.errors())) from None
    scene.source = source
    problems = semantic_problems(scene)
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


# ----------------------------------------------------------- semantic checks
def semantic_problems(scene: Scene) -> list[str]:
    """Everything wrong with the scene as a whole (empty list: fine)."""
    problems = _duplicate_ids(scene)
    furniture = {f.id: f for f in scene.furniture}
    for index, item in enumerate(scene.items):
        problems += _placement_problems(item, index, furniture)
        if item.believed_at is not None and item.believed_at not in furniture:
            problems.append(f"items[{index}].believed_at: expected a furniture id ({', '.join(furniture)}), "
                            f"got {item.believed_at!r}")
    if not problems:
        problems += _overlaps(scene)
    return problems


def _duplicate_ids(scene: Scene) -> list[str]:
    seen: dict[str, str] = {scene.robot.id: "robot.id"}
    problems = []
    entries = [(f"furniture[{i}].id", f.id) for i, f in enumerate(scene.furniture)]
    entries += [(f"items[{i}].id", item.id) for i, item in enumerate(scene.items)]
    for path, identifier in entries:
        if identifier in seen:
            problems.append(f"{path}: duplicate id {identifier!r} (already used by {seen[identifier]})")
        else:
            seen[identifier] = path
    return problems


def _placement_problems(item: Item, index: int, furniture: dict[str, Furniture]) -> list[str]:
    if item.placement is None:
        return []
    place = item.placement
    path = f"items[{index}].placement"
    if place.on not in furniture:
        return [f"{path}.on: expected a furniture id ({', '.join(furniture)}), got {place.on!r}"]
    host = furniture[place.on]
    if place.level >= len(host.levels):
        return [f"{path}.level: expected 0..{len(host.levels) - 1} ({host.id} has {len(host.levels)} levels), "
                f"got {place.level}"]
    x_min, x_max, y_min, y_max = host.inner_extent()
    corners = _footprint(place.offset[0], place.offset[1], place.yaw, item)
    problems = []
    if (corners[:, 0].min() < x_min - TOLERANCE or corners[:, 0].max() > x_max + TOLERANCE
            or corners[:, 1].min() < y_min - TOLERANCE or corners[:, 1].max() > y_max + TOLERANCE):
        problems.append(f"{path}: {item.id} sticks out of {host.id} level {place.level} (usable x "
                        f"{x_min:.3f}..{x_max:.3f}, y {y_min:.3f}..{y_max:.3f} in the furniture frame)")
    if item.size[2] > host.clearance_above(place.level) + TOLERANCE:
        problems.append(f"{path}: {item.id} ({item.size[2]} m tall) does not fit under the board above "
                        f"level {place.level} of {host.id} ({host.clearance_above(place.level):.3f} m free)")
    return problems


def _footprint(x: float, y: float, yaw: float, item: Item) -> np.ndarray:
    """Corners (4x2) of the item's rectangle on the floor plane."""
    hx, hy = item.size[0] / 2, item.size[1] / 2
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    return local @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def _overlaps(scene: Scene) -> list[str]:
    """Pairs of items whose cuboids intersect (separating-axis test, cylinders as boxes)."""
    boxes = []
    for index, item in enumerate(scene.items):
        pose = scene.item_world_pose(item)
        z = pose.position[2]
        corners = _footprint(pose.position[0], pose.position[1], pose.yaw, item)
        boxes.append((index, item, corners, z - item.size[2] / 2, z + item.size[2] / 2))
    problems = []
    for a in range(len(boxes)):
        for b in range(a + 1, len(boxes)):
            ia, item_a, ca, lo_a, hi_a = boxes[a]
            ib, item_b, cb, lo_b, hi_b = boxes[b]
            if hi_a <= lo_b + TOLERANCE or hi_b <= lo_a + TOLERANCE:
                continue
            if _rectangles_overlap(ca, cb):
                problems.append(f"items[{ib}]: {item_b.id} overlaps {item_a.id} (items[{ia}])")
    return problems


def _rectangles_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    for corners in (a, b):
        for k in range(2):
            edge = corners[k + 1] - corners[k]
            axis = np.array([-edge[1], edge[0]])
            axis /= np.linalg.norm(axis)
            pa, pb = a @ axis, b @ axis
            if pa.max() <= pb.min() + TOLERANCE or pb.max() <= pa.min() + TOLERANCE:
                return False
    return True
