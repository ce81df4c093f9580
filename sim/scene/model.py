"""Declarative scene files (``domains/scenes/*.yaml``): models, loading, validation.

The format is documented in ``domains/scenes/README.md``. ``load_scene`` parses the
YAML, validates every field with pydantic and then checks the scene as a whole
(ids, placements, overlaps). Every problem raises ``SceneError`` naming the file,
the field path (``items[3].size``) and what was expected.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, field_validator, model_validator

from core.errors import BatteryConfigError, DockConfigError, SceneError, shown
from core.geometry import Pose
from kb.ontology import FURNITURE_ROLES, OntologyExtension
from core.paths import SCENES_DIR
from sim.scene.checks import TOLERANCE, semantic_problems
from sim.scene.classes import class_problems, scene_ontology
from sim.scene.fields import ID_PATTERN, MAX_MAGNITUDE, Colour, Integer, Number, Size3, Vec2, Vec3, check_id  # noqa: F401
from sim.scene.power import BatterySpec, MarkerSpec, dock_problems, scene_battery_problems
from sim.scene.reader import read_scene_yaml, scene_message

ROBOT_MODELS = ("mobile_panda", "fixed_panda")
#: most items / furniture in one scene (loading and checking are near-linear; this bounds the work)
MAX_ITEMS = 20_000
MAX_FURNITURE = 2_000


class Strict(BaseModel):
    """Unknown keys are errors: a typo must not silently drop a field."""

    model_config = ConfigDict(extra="forbid")


# ------------------------------------------------------------------- models
class Pose2D(Strict):
    """A pose on the floor: position x, y and yaw (radians)."""

    x: Number
    y: Number
    yaw: Number = 0.0


class FreePose(Strict):
    """An item pose given directly: centre of the item's cuboid and yaw."""

    x: Number
    y: Number
    z: Number
    yaw: Number = 0.0


class Furniture(Strict):
    """Shelf, counter, table or basket (or a subclass); pose at its floor centre, front = local +x face.

    ``roles``: what it is for (``home``, ``display``, ``storage``; ``sim.scene.classes``).
    ``kind``: the built class its ``cls`` descends from (``sim.furniture``), set on validation.
    """

    id: str
    cls: str
    roles: list[Literal[FURNITURE_ROLES]] = []  # type: ignore[valid-type]
    pose: Pose2D
    size: Size3 = Field(description="depth, width, height along local x, y, z")
    levels: list[Number] = Field(description="world z of the support surfaces, lowest first")
    board: Number = Field(0.02, gt=0, description="board (and side/back/wall) thickness")
    colour: Colour = [0.75, 0.6, 0.45, 1.0]
    #: a dock's fiducial (``sim.scene.power``): required on a dock, refused elsewhere
    marker: MarkerSpec | None = None

    @field_validator("id")
    @classmethod
    def _snake_id(cls, value: str) -> str:
        return check_id(value)

    _kind: str = PrivateAttr("")

    @field_validator("levels")
    @classmethod
    def _levels_increasing(cls, value: list[float]) -> list[float]:
        if not value or any(v <= 0 for v in value) or any(b <= a for a, b in zip(value, value[1:])):
            raise ValueError(f"expected one or more increasing positive heights, got {shown(value)}")
        return value

    @model_validator(mode="after")
    def _levels_inside(self) -> "Furniture":
        if self.levels[-1] > self.size[2] + TOLERANCE:
            raise ValueError(f"levels: the highest level {self.levels[-1]} is above the height {self.size[2]}")
        depth, width, height = self.size
        if 2 * self.board >= min(depth, width) or self.board >= height:
            raise ValueError(f"board: {self.board} m is too thick for size {self.size}; expected less than half "
                             f"the depth and the width and less than the height")
        spacing = min((b - a for a, b in zip(self.levels, self.levels[1:])), default=math.inf)
        if self.board >= spacing:
            raise ValueError(f"board: {self.board} m is as thick as the level spacing ({spacing:.3f} m); "
                             f"expected a board thinner than the gap between levels")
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
    level: Integer = Field(0, ge=0)
    offset: Vec2 = [0.0, 0.0]
    yaw: Number = 0.0


class Item(Strict):
    """A graspable object: a box or an upright cylinder (size = diameter, diameter, height), or a
    ``compound`` of ``boxes`` ([centre, size] each, in the item's frame, whose origin is the
    centre of their bounding cuboid ``size``: a peg rail, a tag with a loop to hang it by)."""

    id: str
    cls: str
    shape: Literal["box", "cylinder", "compound"]
    size: Size3
    boxes: list[tuple[Vec3, Size3]] | None = None
    mass: Number = Field(gt=0)
    colour: Colour = [0.8, 0.2, 0.2, 1.0]
    placement: Placement | None = None
    pose: FreePose | None = None
    believed_at: str | None = None

    @field_validator("id")
    @classmethod
    def _snake_id(cls, value: str) -> str:
        return check_id(value)

    @model_validator(mode="after")
    def _one_location(self) -> "Item":
        if (self.placement is None) == (self.pose is None):
            raise ValueError("expected exactly one of 'placement' (on a furniture level) or 'pose' (free)")
        if self.shape == "cylinder" and abs(self.size[0] - self.size[1]) > TOLERANCE:
            raise ValueError(f"size: a cylinder needs [diameter, diameter, height], got {self.size}")
        if (self.shape == "compound") != (self.boxes is not None):
            raise ValueError("boxes: expected for shape 'compound' (and only for it)")
        if self.boxes is not None:
            _check_compound(self.boxes, self.size)
        if "believed_at" not in self.model_fields_set and self.placement is not None:
            self.believed_at = self.placement.on
        return self

    def world_pose(self, host: "Furniture | None") -> Pose:
        """World pose of the cuboid centre; ``host``: the furniture of the placement (if placed)."""
        if self.pose is not None:
            return Pose.from_xyz_yaw(self.pose.x, self.pose.y, self.pose.z, self.pose.yaw)
        placement = self.placement
        z = host.levels[placement.level] + self.size[2] / 2
        local = Pose.from_xyz_yaw(placement.offset[0], placement.offset[1], z, placement.yaw)
        return host.world_from_furniture().compose(local)


def _check_compound(boxes, size) -> None:
    """A compound's boxes must fill its bounding cuboid ``size``, centred on the item's origin."""
    if not boxes:
        raise ValueError("boxes: expected at least one [centre, size] box")
    low = [min(c[i] - s[i] / 2 for c, s in boxes) for i in range(3)]
    high = [max(c[i] + s[i] / 2 for c, s in boxes) for i in range(3)]
    extent = [h - lo for h, lo in zip(high, low)]
    if any(abs(e - s) > TOLERANCE for e, s in zip(extent, size)) or \
            any(abs(h + lo) > TOLERANCE for h, lo in zip(high, low)):
        raise ValueError(f"boxes: their bounding cuboid is {[round(e, 4) for e in extent]} centred at "
                         f"{[round((h + lo) / 2, 4) for h, lo in zip(high, low)]}; expected size {[round(float(v), 4) for v in size]} "
                         f"centred at the origin")


class RobotSpec(Strict):
    model: str
    id: str = "robot_1"
    #: the id of the robot's hand in the KB (``grasped_by(Item, Hand)``): one namespace with
    #: the scene's ids, so the scene checks refuse an item or furniture of the same name
    hand: str = "hand_1"
    base: Pose2D
    #: the mobile robot's battery (``sim.scene.power``); none: it never runs down
    battery: BatterySpec | None = None

    @field_validator("id", "hand")
    @classmethod
    def _snake_id(cls, value: str) -> str:
        return check_id(value)

    @field_validator("model")
    @classmethod
    def _known_model(cls, value: str) -> str:
        if value not in ROBOT_MODELS:
            raise ValueError(f"expected a robot model, one of {', '.join(ROBOT_MODELS)}; got {shown(value)}")
        return value


class CameraSpec(Strict):
    """A fixed viewpoint for snapshots (not a sensor of the robot)."""

    eye: Vec3
    target: Vec3
    fov: Number = Field(60.0, gt=0, lt=180)
    width: Integer = Field(640, gt=0)
    height: Integer = Field(480, gt=0)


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
    furniture: list[Furniture] = Field(max_length=MAX_FURNITURE)
    items: list[Item] = Field([], max_length=MAX_ITEMS)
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
        raise SceneError(f"Unknown furniture {shown(furniture_id)}; known: {known_ids(self.furniture)}")

    def item_by_id(self, item_id: str) -> Item:
        for item in self.items:
            if item.id == item_id:
                return item
        raise SceneError(f"Unknown item {shown(item_id)}; known: {known_ids(self.items)}")

    def item_world_pose(self, item: Item | str) -> Pose:
        """World pose of the item's cuboid centre, placement resolved through its furniture."""
        item = self.item_by_id(item) if isinstance(item, str) else item
        host = None if item.placement is None else self.furniture_by_id(item.placement.on)
        return item.world_pose(host)

    def items_on(self, furniture_id: str, level: int | None = None) -> list[Item]:
        """Items placed (in the file) on a furniture, optionally on one level."""
        return [i for i in self.items if i.placement and i.placement.on == furniture_id
                and (level is None or i.placement.level == level)]


def known_ids(entries: list, limit: int = 20) -> str:
    """The first ``limit`` ids of ``entries``, for a message (a scene may hold 10,000 items)."""
    ids = ", ".join(e.id for e in entries[:limit])
    return ids + (f", ... ({len(entries)} in all)" if len(entries) > limit else "")


# ------------------------------------------------------------------ loading
def available_scenes() -> list[str]:
    return sorted(path.stem for path in SCENES_DIR.glob("*.yaml"))


def resolve_scene_path(name_or_path: str | Path) -> Path:
    """A scene name (file stem under domains/scenes/) or a path to a YAML file."""
    if not isinstance(name_or_path, (str, Path)):
        raise SceneError(f"scene: expected a scene name or a path, got {shown(name_or_path)}")
    available = f"available: {', '.join(available_scenes())}"
    try:
        candidate = Path(name_or_path)
        if candidate.suffix in (".yaml", ".yml") or candidate.exists():
            if not candidate.exists():
                raise SceneError(f"Scene file {shown(str(candidate))} does not exist; expected a path to a "
                                 f"scene file or a scene name ({available})")
            return candidate
        path = SCENES_DIR / f"{name_or_path}.yaml"
        if not path.exists():
            raise SceneError(f"Unknown scene {shown(str(name_or_path))}; {available}")
    except (OSError, ValueError) as error:  # a name with a NUL byte, too long for the file system
        if isinstance(error, SceneError):
            raise
        reason = getattr(error, "strerror", None) or str(error)[:80]
        raise SceneError(f"Unknown scene {shown(str(name_or_path))} ({reason}); {available}") from None
    return path


def load_scene(name_or_path: str | Path) -> Scene:
    """Load and validate a scene; raises ``SceneError`` naming file, field and expectation.

    Files larger than ``sim.scene.reader.MAX_FILE_BYTES``, nested deeper than ``MAX_DEPTH`` or
    expanding (aliases included) to more than ``MAX_NODES`` values are refused.
    """
    path = resolve_scene_path(name_or_path)
    data = read_scene_yaml(path)
    return scene_from_dict(data, source=path.name, base_dir=path.parent)


def scene_from_dict(data: Any, *, source: str = "<memory>", base_dir: str | Path = ".") -> Scene:
    """Validate a parsed scene (fields, classes against the ontology, then the scene as a whole).

    ``base_dir``: where the scene's relative ``ontology`` files are.
    """
    if data is None:
        raise SceneError(scene_message(source, ["the file is empty; expected a mapping with name, robot, "
                                                "furniture and items"]))
    if not isinstance(data, dict):
        raise SceneError(scene_message(source, [f"expected a mapping at the top level (name, robot, furniture, "
                                                f"items), got {type(data).__name__} {shown(data)}"]))
    try:
        scene = Scene.model_validate(data)
    except ValidationError as error:
        raise SceneError(scene_message(source, [_describe(e) for e in error.errors()])) from None
    except RecursionError:  # a dict built in memory, nested without bound
        raise SceneError(scene_message(source, ["nested too deep; expected a scene a few levels deep"])) from None
    scene.source = source
    scene._base_dir = Path(base_dir)
    problems = class_problems(scene, scene_ontology(scene)) or semantic_problems(scene)
    if problems:
        raise SceneError(scene_message(source, problems))
    for check, error in ((scene_battery_problems, BatteryConfigError), (dock_problems, DockConfigError)):
        if problems := check(scene):
            raise error(scene_message(source, problems))
    return scene


def _describe(error: dict) -> str:
    """One pydantic error as ``items[3].size: expected ..., got ...``."""
    path = ""
    for part in error["loc"]:
        part = part if isinstance(part, int) or len(str(part)) <= 40 else shown(part, 40)
        path += f"[{part}]" if isinstance(part, int) else (f".{part}" if path else str(part))
    message = error["msg"].removeprefix("Value error, ")
    if "got" not in message and error["type"] not in ("missing",):
        message += f", got {shown(error.get('input'))}"
    return f"{path or '<top>'}: {message}"
