"""The PyBullet world of a scene: floor, furniture from boxes, items, the robot.

Each ``SimWorld`` owns its own PyBullet client (``DIRECT`` unless ``gui=True``) and
passes ``physicsClientId`` everywhere, so several worlds (e.g. a planning copy and
the executing one) coexist in one process. Ground truth (``ground_truth_pose``) is
for tests and benchmarks only; the planner learns poses through ``sim.perception``.
"""

from __future__ import annotations

import math
import struct
import zlib
from pathlib import Path

import numpy as np
import pybullet as p
import pybullet_data

from core.errors import FaultConfigError, SceneError
from core.status import ExecutionStatus
from core.geometry import Pose, quaternion_from_yaw
from sim import dock as docking
from sim import execution
from sim.battery import Battery
from sim.faults import FaultConfig, FaultInjector
from sim.furniture import furniture_boxes
from sim.robots import Robot
from sim.scene import Furniture, Item, Scene, load_scene
from sim.scene.checks import FLOOR_ID

TIME_STEP = 1.0 / 240.0
ITEM_FRICTION = 0.9


class SimWorld:
    """A scene loaded into PyBullet, with execution and fault injection.

    Parameters: ``scene`` (a ``Scene``, scene name or path), ``gui`` (open the
    PyBullet GUI), ``seed`` (seeds the world's generator when ``faults`` has none),
    ``faults`` (a ``FaultConfig``).
    """

    def __init__(self, scene: Scene | str | Path, *, gui: bool = False, seed: int = 0,
                 faults: FaultConfig | None = None):
        self.scene = scene if isinstance(scene, Scene) else load_scene(scene)
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        self.seed = seed
        self.faults = faults or FaultConfig(seed=seed)
        self.injector = FaultInjector(self.faults)
        self.rng = np.random.default_rng(seed)
        self.steps = 0
        self.epoch = 0.0  # simulated seconds before this world was built (continue_clock_after)
        self.action_count = 0
        self._bodies: dict[str, int] = {}
        self._names: dict[int, str] = {}
        self._classes: dict[str, str] = {}
        self._sizes: dict[str, tuple[float, float, float]] = {}
        self.grasp_constraint: int | None = None
        self.grasped: str | None = None
        self.hand_from_object: Pose | None = None
        self.grasp_z = 0.0            # the held object's height when it was grasped
        self.slip_pending = False     # this grasp fails during the lift (faults)
        spec = self.scene.robot.battery
        self.battery: Battery | None = Battery.from_spec(spec) if spec is not None else None
        self.charging = False         # a dock's contacts are charging the battery (sim.dock.charge)
        self.dock_contacts: dict[str, int] = {}  # dock id -> its charging contacts' body
        self.time_step = TIME_STEP
        self._marker_camera = None
        p.setGravity(0, 0, -9.81, physicsClientId=self.client)
        p.setTimeStep(TIME_STEP, physicsClientId=self.client)
        self._build()
        self._check_faults()

    def _check_faults(self) -> None:
        """The bodies the faults name exist in this world (else FaultConfigError, and the
        client is freed)."""
        single = isinstance(self.faults.contact_stop, dict)
        for index, entry in enumerate(self.faults.contact_stops):
            if entry["contact"] not in self._bodies:
                self.close()
                where = "contact_stop" if single else f"contact_stop[{index}]"
                raise FaultConfigError(f"{where}.contact: unknown body {entry['contact']!r}; "
                                       f"known: {', '.join(sorted(self._bodies))}")

    # ----------------------------------------------------------- lifecycle
    def close(self) -> None:
        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = None

    def __enter__(self) -> "SimWorld":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    @property
    def time(self) -> float:
        """Simulated seconds since the world was built, after ``epoch``."""
        return self.epoch + self.steps * TIME_STEP

    def continue_clock_after(self, seconds: float) -> None:
        """Let this world's clock run on after ``seconds`` (one step later): a world rebuilt
        on a shared store whose last event is at ``seconds`` stamps every new event later,
        and conflicts are settled by time."""
        self.epoch = max(self.epoch, float(seconds) + TIME_STEP - self.steps * TIME_STEP)

    def step(self, count: int = 1) -> None:
        for _ in range(count):
            p.stepSimulation(physicsClientId=self.client)
        self.steps += count
        if self.battery is not None:  # idle drain, or charging at a dock, as simulated time passes
            (self.battery.charge if self.charging else self.battery.idle)(count * TIME_STEP)

    def advance_clock(self, seconds: float) -> None:
        """Let ``seconds`` of simulated time pass without stepping physics: only while nothing
        moves (the robot charging at a dock, sim.dock.charge); the battery charges or idles."""
        count = max(1, int(math.ceil(seconds / TIME_STEP)))
        self.steps += count
        if self.battery is not None:
            (self.battery.charge if self.charging else self.battery.idle)(count * TIME_STEP)

    def note_base_travel(self, metres: float) -> None:
        """The base moved ``metres`` (sim.execution, sim.dock): the battery pays for it."""
        if self.battery is not None:
            self.battery.drive(metres)

    def settle(self, seconds: float = 0.5) -> None:
        """Let physics run so loose objects come to rest."""
        self.step(max(1, int(seconds / TIME_STEP)))

    # ------------------------------------------------------------- building
    def _build(self) -> None:
        floor = p.loadURDF(str(Path(pybullet_data.getDataPath()) / "plane.urdf"), physicsClientId=self.client)
        self._register(FLOOR_ID, floor, "Floor")
        for furniture in self.scene.furniture:
            self._register(furniture.id, self._build_furniture(furniture), furniture.cls, tuple(furniture.size))
            if furniture.kind == docking.DOCK_KIND:
                contacts = docking.build_dock(self, furniture)
                self.dock_contacts[furniture.id] = contacts
                self._register(docking.contacts_name(furniture.id), contacts, "ChargingContacts")
        for item in self.scene.items:
            self._register(item.id, self._build_item(item), item.cls, tuple(item.size))
        spec = self.scene.robot
        self.robot = Robot(self.client, spec.model, base=(spec.base.x, spec.base.y, spec.base.yaw), robot_id=spec.id,
                           hand_id=spec.hand)
        self._register(spec.id, self.robot.body, "Robot")
        self.settle(0.25)

    def _register(self, name: str, body: int, cls: str, size=None) -> None:
        self._bodies[name] = body
        self._names[body] = name
        self._classes[name] = cls
        if size is not None:
            self._sizes[name] = size

    def _build_furniture(self, furniture: Furniture) -> int:
        """One static body per furniture, a compound of boxes (see domains/scenes/README.md)."""
        boxes = furniture_boxes(furniture)
        half_extents = [list(np.asarray(size) / 2) for _, size in boxes]
        positions = [list(centre) for centre, _ in boxes]
        collision = p.createCollisionShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=half_extents,
                                                collisionFramePositions=positions, physicsClientId=self.client)
        visual = p.createVisualShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=half_extents,
                                          visualFramePositions=positions, rgbaColors=[furniture.colour] * len(boxes),
                                          physicsClientId=self.client)
        body = p.createMultiBody(0, collision, visual, [furniture.pose.x, furniture.pose.y, 0.0],
                                 quaternion_from_yaw(furniture.pose.yaw), physicsClientId=self.client)
        p.changeDynamics(body, -1, lateralFriction=ITEM_FRICTION, physicsClientId=self.client)
        return body

    def _build_item(self, item: Item) -> int:
        pose = self.scene.item_world_pose(item)
        return self.create_object(item.shape, item.size, item.mass, item.colour, pose, boxes=item.boxes)

    def create_object(self, shape: str, size, mass: float, colour, pose: Pose, *, boxes=None) -> int:
        """A box or upright cylinder body with the given full extents and mass (a ``compound``:
        its ``boxes``, (centre, size) each in the body's frame)."""
        sx, sy, sz = size
        if shape == "compound":
            half = [[float(v) / 2 for v in extent] for _, extent in boxes]
            centres = [[float(v) for v in centre] for centre, _ in boxes]
            collision = p.createCollisionShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=half,
                                                    collisionFramePositions=centres, physicsClientId=self.client)
            visual = p.createVisualShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=half,
                                              visualFramePositions=centres, rgbaColors=[list(colour)] * len(boxes),
                                              physicsClientId=self.client)
        elif shape == "box":
            collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=[sx / 2, sy / 2, sz / 2], physicsClientId=self.client)
            visual = p.createVisualShape(p.GEOM_BOX, halfExtents=[sx / 2, sy / 2, sz / 2], rgbaColor=colour,
                                         physicsClientId=self.client)
        else:
            collision = p.createCollisionShape(p.GEOM_CYLINDER, radius=sx / 2, height=sz, physicsClientId=self.client)
            visual = p.createVisualShape(p.GEOM_CYLINDER, radius=sx / 2, length=sz, rgbaColor=colour,
                                         physicsClientId=self.client)
        body = p.createMultiBody(mass, collision, visual, list(pose.position), list(pose.orientation),
                                 physicsClientId=self.client)
        p.changeDynamics(body, -1, lateralFriction=ITEM_FRICTION, spinningFriction=0.001, rollingFriction=0.0005,
                         physicsClientId=self.client)
        return body

    # --------------------------------------------------------------- lookup
    def body_of(self, name: str) -> int:
        if name not in self._bodies:
            raise SceneError(f"Unknown body {name!r}; known: {', '.join(sorted(self._bodies))}")
        return self._bodies[name]

    def name_of(self, body: int) -> str:
        return self._names.get(body, f"body_{body}")

    def class_of(self, name: str) -> str:
        return self._classes[name]

    def size_of(self, name: str) -> tuple[float, float, float]:
        return self._sizes[name]

    def item_ids(self) -> list[str]:
        """Ids of the movable objects (scene items and any spawned obstacle)."""
        return [name for name, cls in self._classes.items() if name in self._sizes
                and name not in {f.id for f in self.scene.furniture}]

    def remove_object(self, name: str) -> None:
        """Take a movable object out of the world (a customer took it away)."""
        if name not in self.item_ids():
            raise SceneError(f"remove_object: {name!r} is not a movable object; known: {', '.join(sorted(self.item_ids()))}")
        if self.grasp_constraint is not None and self.grasped == name:
            raise SceneError(f"remove_object: the robot holds {name!r}")
        body = self._bodies.pop(name)
        p.removeBody(body, physicsClientId=self.client)
        del self._names[body], self._classes[name]
        self._sizes.pop(name, None)

    def replace_body(self, name: str, body: int) -> None:
        """From now on the movable object ``name`` is ``body`` (built by another package: a learned
        skill's open container stands in the scene file as a box of its size); the body that
        stood for it is removed from the world."""
        if name not in self.item_ids():
            raise SceneError(f"replace_body: {name!r} is not a movable object; known: {', '.join(sorted(self.item_ids()))}")
        if self.grasped == name:
            raise SceneError(f"replace_body: the robot holds {name!r}")
        old = self._bodies[name]
        p.removeBody(old, physicsClientId=self.client)
        del self._names[old]
        self._bodies[name], self._names[body] = body, name

    def obstacle_bodies(self, exclude=()) -> list[int]:
        """Every body except the robot and the named ones (e.g. the held object)."""
        skip = {self.robot.body} | {self.body_of(name) if isinstance(name, str) else name for name in exclude}
        return [body for body in self._names if body not in skip]

    def ground_truth_pose(self, name: str) -> Pose:
        """The simulator's true pose of a body. Tests and benchmarks only, never the planner."""
        if name == self.robot.id:
            return self.robot.base_pose()
        position, orientation = p.getBasePositionAndOrientation(self.body_of(name), physicsClientId=self.client)
        return Pose(tuple(position), tuple(orientation))

    # ------------------------------------------------------------ snapshots
    def snapshot(self, path, camera: str = "overview") -> Path:
        """Write a PNG from a named scene camera ("robot" = the robot's own camera)."""
        if camera == "robot":
            width, height = 640, 480
            view, projection = self.robot.camera_matrices(width, height)
        else:
            if camera not in self.scene.cameras:
                raise SceneError(f"Unknown camera {camera!r}; known: robot, {', '.join(self.scene.cameras)}")
            spec = self.scene.cameras[camera]
            width, height = spec.width, spec.height
            view = p.computeViewMatrix(spec.eye, spec.target, [0, 0, 1], physicsClientId=self.client)
            projection = p.computeProjectionMatrixFOV(spec.fov, width / height, 0.05, 20.0, physicsClientId=self.client)
        _, _, rgba, _, _ = p.getCameraImage(width, height, view, projection, renderer=p.ER_TINY_RENDERER,
                                            physicsClientId=self.client)
        rgb = np.asarray(rgba, np.uint8).reshape(height, width, 4)[:, :, :3]
        path = Path(path)
        write_png(path, rgb)
        return path

    # ------------------------------------------------------------ execution
    def follow_arm_path(self, path, *, held=None, allowed_contacts=(), phase: str = ""):
        if self.battery is not None and self.battery.ran_flat:
            return execution.ExecutionResult(ExecutionStatus.INVALID, "arm", message="the battery is flat")
        result = execution.follow_arm_path(self, path, held=held, allowed_contacts=allowed_contacts, phase=phase)
        if self.battery is not None:
            self.battery.arm(result.duration_s)
        return result

    def follow_base_path(self, path, *, allowed_contacts=(), phase: str = ""):
        if self.battery is not None and self.battery.ran_flat:
            return execution.ExecutionResult(ExecutionStatus.INVALID, "base", message="the battery is flat")
        return execution.follow_base_path(self, path, allowed_contacts=allowed_contacts, phase=phase)

    # ----------------------------------------------------- docking (tmi.interfaces.DockingBase)
    def drive_base(self, velocity, *, duration_s: float):
        """Drive the base at (vx, vy, wz) in its own frame for ``duration_s`` (sim.dock)."""
        return docking.drive_base(self, velocity, duration_s)

    def charging_contact(self) -> str | None:
        """The dock whose charging contacts touch the robot's contact plate, if any."""
        return docking.charging_contact(self)

    def charge(self, *, until_fraction: float, max_s: float) -> float:
        """Charge at the touching dock up to ``until_fraction`` of the capacity (at most ``max_s``
        simulated seconds); returns the level (Wh)."""
        return docking.charge(self, until_fraction, max_s)

    def battery_level(self) -> float | None:
        """The battery's level (Wh), None without a battery."""
        return None if self.battery is None else self.battery.level_wh

    def observe_marker(self, marker_id: int, size_m: float, dictionary: str = "4x4_50"):
        """Render the robot's camera and find the ArUco marker (sim.fiducial): its pose in the
        base frame, or None when it is not in view."""
        if self._marker_camera is None:
            from sim.fiducial import MarkerCamera  # OpenCV only for worlds that look for markers
            self._marker_camera = MarkerCamera(self, width=400, height=300)
        return self._marker_camera.observe(marker_id, size_m, dictionary)

    def close_gripper(self):
        return execution.close_gripper(self)

    def open_gripper(self, *, settle_s: float = 0.5):
        return execution.open_gripper(self, settle_s=settle_s)

    def held_object(self) -> str | None:
        return execution.held_object(self)

    def hand_contacts(self, name: str):
        """What of the robot touches ``name`` now (``execution.hand_contacts``)."""
        return execution.hand_contacts(self, name)

    # --------------------------------------------------------------- faults
    def trigger_extra_obstacle(self) -> str:
        """Spawn the configured extra obstacle now (a static box named ``obstacle_1``)."""
        spec = self.faults.extra_obstacle or {"size": [0.1, 0.1, 0.3], "pose": {"x": 0.0, "y": 0.0, "z": 0.15}}
        pose = spec["pose"]
        size = tuple(float(v) for v in spec["size"])
        name = f"obstacle_{sum(1 for n in self._names.values() if n.startswith('obstacle_')) + 1}"
        body = self.create_object("box", size, 1.0, [0.2, 0.2, 0.2, 1.0],
                                  Pose.from_xyz_yaw(pose["x"], pose["y"], pose.get("z", size[2] / 2), pose.get("yaw", 0.0)))
        p.changeDynamics(body, -1, mass=0.0, physicsClientId=self.client)
        self._register(name, body, "Obstacle", size)
        self.injector.obstacle_spawned = True
        return name

    def begin_action(self) -> None:
        """Count an execution call and fire the extra obstacle when it is due."""
        if self.injector.obstacle_due(self.action_count):
            self.trigger_extra_obstacle()
        self.action_count += 1


def write_png(path: Path, rgb: np.ndarray) -> None:
    """A minimal PNG writer (8-bit RGB), so snapshots need no imaging library."""
    height, width, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[row].tobytes() for row in range(height))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6))
                     + chunk(b"IEND", b""))


