"""The scene format's power blocks: a robot's ``battery`` and a dock's fiducial ``marker``,
with the checks beyond their field types that ``sim.scene`` raises as named errors
(``BatteryConfigError``, ``DockConfigError``). The battery and the dock at run time are
``sim.battery`` and ``sim.dock``; the format is in ``domains/scenes/README.md``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pydantic import BaseModel, ConfigDict

from core.errors import shown
from sim.scene.fields import Integer, Number

if TYPE_CHECKING:
    from sim.scene import Scene


class BatterySpec(BaseModel):
    """``robot.battery`` of a scene file; ``level_wh`` defaults to a full battery."""

    model_config = ConfigDict(extra="forbid")

    capacity_wh: Number
    level_wh: Number | None = None
    #: the Task Manager posts a recharge goal when the level falls below this
    recharge_below_wh: Number
    drain_wh_per_m: Number
    drain_wh_per_arm_s: Number
    idle_wh_per_s: Number
    #: how fast the charging contacts fill it while docked
    charge_wh_per_s: Number


#: the drains and the charge rate: each must be zero or more
RATES = ("drain_wh_per_m", "drain_wh_per_arm_s", "idle_wh_per_s", "charge_wh_per_s")


def battery_problems(spec: BatterySpec | None, where: str = "robot.battery") -> list[str]:
    """Everything wrong with a battery block beyond its field types (empty: fine)."""
    if spec is None:
        return []
    problems = []
    if spec.capacity_wh <= 0:
        problems.append(f"{where}.capacity_wh: expected a positive capacity (Wh), got {shown(spec.capacity_wh)}")
    for name in RATES:
        value = getattr(spec, name)
        if value < 0:
            problems.append(f"{where}.{name}: expected a rate of zero or more, got {shown(value)} "
                            f"(a negative drain would charge the robot as it drives)")
    if spec.charge_wh_per_s == 0:
        problems.append(f"{where}.charge_wh_per_s: expected a positive charge rate, got 0 (docking would "
                        f"never recharge the robot)")
    level = spec.capacity_wh if spec.level_wh is None else spec.level_wh
    if not 0 <= level <= spec.capacity_wh:
        problems.append(f"{where}.level_wh: expected a level in 0..{spec.capacity_wh:g} (the capacity), "
                        f"got {shown(level)}")
    if not 0 <= spec.recharge_below_wh < spec.capacity_wh:
        problems.append(f"{where}.recharge_below_wh: expected a threshold in 0..{spec.capacity_wh:g} (below the "
                        f"capacity_wh), got {shown(spec.recharge_below_wh)}")
    return problems


def scene_battery_problems(scene: "Scene") -> list[str]:
    problems = battery_problems(scene.robot.battery)
    if scene.robot.battery is not None and scene.robot.model != "mobile_panda":
        problems.append(f"robot.battery: only a mobile robot has a battery; got model {shown(scene.robot.model)}")
    return problems


#: scene name of a marker dictionary -> how many markers it has
MARKER_DICTIONARIES = {"4x4_50": 50, "4x4_100": 100, "5x5_50": 50, "6x6_50": 50}
#: the built class of docks (``sim.furniture.FURNITURE_BUILDERS``), from the ontology's kp:Dock
DOCK_KIND = "Dock"
#: charging contacts on the front face: a block standing out CONTACTS_DEPTH_M from it (m), so the
#: robot's chassis front (its contact plate, 0.25 m ahead of its centre) touches them while its
#: folded arm (up to 0.34 m ahead) stays clear of the panel; its width, height and centre height (m):
#: the mobile base's chassis spans z 0.01..0.31 m
CONTACTS_DEPTH_M = 0.14
CONTACTS_WIDTH_M = 0.30
CONTACTS_HEIGHT_M = 0.10
CONTACTS_Z_M = 0.16
#: the marker's cells across are its data cells plus a black border cell on each side; a white
#: quiet zone of QUIET_CELLS cells on each side lets the detector find the border on any background
BORDER_CELLS = 1
QUIET_CELLS = 1


def marker_cells(dictionary: str) -> int:
    return int(dictionary.split("x")[0]) + 2 * BORDER_CELLS


def plate_side(marker_size_m: float, dictionary: str) -> float:
    """Side of the white plate the marker is printed on (marker plus quiet zone)."""
    cells = marker_cells(dictionary)
    return marker_size_m * (cells + 2 * QUIET_CELLS) / cells


class MarkerSpec(BaseModel):
    """A dock's fiducial: ArUco ``id`` of ``dictionary``, black square ``size`` (m), centre ``height``
    (m) and ``offset`` (m) along the dock's local y from its centre line (the charging contacts are
    on the centre line; a marker in front of the robot's side-mounted camera is not hidden by its
    folded arm at close range)."""

    model_config = ConfigDict(extra="forbid")

    id: Integer
    size: Number
    height: Number
    offset: Number = 0.0
    dictionary: str = "4x4_50"


def contacts_name(dock_id: str) -> str:
    """The world's name of a dock's charging contacts; the hyphen keeps it out of the scene's ids."""
    return f"{dock_id}-contacts"


def dock_problems(scene: "Scene") -> list[str]:
    """Docks without a marker, markers on what is no dock, markers that do not fit on the face."""
    problems = []
    for index, furniture in enumerate(scene.furniture):
        where = f"furniture[{index}]"
        is_dock = furniture.kind == DOCK_KIND
        marker = furniture.marker
        if is_dock and marker is None:
            problems.append(f"{where} ({furniture.id}, class {furniture.cls}): a dock needs a fiducial `marker: "
                            f"{{id, size, height}}` (the robot servoes to it from the camera's view of it)")
        if marker is None:
            continue
        if not is_dock:
            problems.append(f"{where}.marker: only a dock carries a marker; {furniture.id} is a {furniture.cls}")
            continue
        if marker.dictionary not in MARKER_DICTIONARIES:
            problems.append(f"{where}.marker.dictionary: expected one of {', '.join(MARKER_DICTIONARIES)}, "
                            f"got {shown(marker.dictionary)}")
            continue
        count = MARKER_DICTIONARIES[marker.dictionary]
        if not 0 <= marker.id < count:
            problems.append(f"{where}.marker.id: expected 0..{count - 1} ({marker.dictionary}), got {marker.id}")
        side = plate_side(marker.size, marker.dictionary) if marker.size > 0 else 0.0
        _, width, height = furniture.size
        if marker.size <= 0 or side / 2 + abs(marker.offset) > width / 2:
            problems.append(f"{where}.marker: expected a positive size whose plate ({side:.3f} m with its quiet "
                            f"zone, offset {marker.offset:g} m) fits the dock's width {width:g} m, got size "
                            f"{shown(marker.size)}")
        elif not CONTACTS_Z_M + CONTACTS_HEIGHT_M / 2 + side / 2 <= marker.height <= height - side / 2:
            problems.append(f"{where}.marker.height: expected the plate above the charging contacts and below "
                            f"the top ({CONTACTS_Z_M + CONTACTS_HEIGHT_M / 2 + side / 2:.3f}.."
                            f"{height - side / 2:.3f} m), got {shown(marker.height)}")
    return problems


