"""A scripted teacher: tabletop demonstrations of stacking and hanging, seeded.

The teacher builds a SimWorld (a fixed Panda at a table, cameras around it), renders the
"before" views, moves one object with its own hand (``sim.compound.set_pose``: not the
robot, and nothing the learner can read), lets physics settle, and renders the "after"
views. The learner receives only the two lists of depth images and the workspace bounds
(``Views``), never an id or a pose.

Objects are drawn from the catalogues below by seed; a benchmark draws demonstrations
and test scenes from disjoint shape parameters (``split``) so the robot executes on
objects it never saw.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from core.geometry import Pose, quaternion_from_yaw
from evaluation import clouds as C
from sim.compound import add_compound, set_pose
from sim.depth import depth_views, workspace_bounds
from sim.scene.model import scene_from_dict
from sim.world import SimWorld

TABLE_TOP_M = 0.72
TABLE_X = 0.55
LOOK_POINTS = ((0.5, -0.15, 0.75), (0.5, 0.15, 0.75))


@dataclass
class Views:
    """What the learner gets of one demonstration: before / after depth images, the workspace."""

    before: list
    after: list
    bounds: tuple


def table_scene(items=(), *, name: str = "demo_table") -> dict:
    """A scene dict: fixed Panda, table_1 in front, four cameras around the table."""
    cameras = {}
    for n, (dx, dy) in enumerate(((0.9, 0.0), (0.0, 0.9), (0.0, -0.9), (0.65, 0.65))):
        cameras[f"cam_{n}"] = {"eye": [round(TABLE_X + dx, 3), dy, round(TABLE_TOP_M + 0.6, 3)],
                               "target": [TABLE_X, 0.0, round(TABLE_TOP_M + 0.05, 3)],
                               "fov": 50, "width": 320, "height": 240}
    cameras["cam_robot_side"] = {"eye": [-0.2, 0.0, round(TABLE_TOP_M + 0.55, 3)], "target": [TABLE_X, 0.0, TABLE_TOP_M],
                                 "fov": 50, "width": 320, "height": 240}
    return {"name": name, "robot": {"model": "fixed_panda", "id": "robot_1", "base": {"x": 0.0, "y": 0.0, "yaw": 0.0}},
            "cameras": cameras,
            "furniture": [{"id": "table_1", "cls": "Table", "pose": {"x": TABLE_X, "y": 0.0, "yaw": math.pi},
                           "size": [0.5, 0.9, TABLE_TOP_M], "levels": [TABLE_TOP_M], "board": 0.03}],
            "items": list(items)}


def capture(world: SimWorld, seed: int) -> list:
    return depth_views(world, look_points=LOOK_POINTS, seed=seed)


def bounds_of(world: SimWorld):
    return workspace_bounds(world.scene.furniture_by_id("table_1"), height_m=0.5)


# ------------------------------------------------------------------ stacking
BOTTOMS = {"train": ((0.13, 0.2), (0.05, 0.1)), "test": ((0.15, 0.24), (0.04, 0.09))}
TOP_KINDS = {"train": ("mug", "box"), "test": ("can", "box")}


def _top_object(kind: str, rng) -> tuple[list, float]:
    """(boxes of the shape, its footprint's larger side) for a stacking top."""
    if kind == "mug":
        d = float(rng.uniform(0.065, 0.085))
        return C.mug(diameter=d, height=float(rng.uniform(0.08, 0.1))), d + 0.045
    if kind == "can":
        d = float(rng.uniform(0.06, 0.075))
        return [((0.0, 0.0, 0.06), (d, d, 0.12))], d
    s = float(rng.uniform(0.05, 0.08))
    return C.solid_box(s, float(rng.uniform(0.05, 0.08)), float(rng.uniform(0.06, 0.11))), s


def stacking_demo(seed: int, *, split: str = "train", move: str = "stack", top: str | None = None) -> Views:
    """One demonstration: a top object is put on a box. ``move``: ``stack``; ``none`` (nothing
    changes) and ``two`` (a second, unrelated object moves too) make bad demonstrations.
    ``top``: the top object's kind (``mug``, ``can``, ``box``; default drawn from the split's)."""
    rng = np.random.default_rng(seed)
    (side_lo, side_hi), (h_lo, h_hi) = BOTTOMS[split]
    bottom = C.solid_box(float(rng.uniform(side_lo, side_hi)), float(rng.uniform(side_lo, side_hi) * 0.8),
                         float(rng.uniform(h_lo, h_hi)))
    kind = str(rng.choice(TOP_KINDS[split]))
    top, _ = _top_object(top or kind, rng)
    world = SimWorld(scene_from_dict(table_scene()), seed=seed)
    try:
        bottom_pose = Pose.from_xyz_yaw(TABLE_X + rng.uniform(-0.05, 0.05), -0.16 + rng.uniform(-0.04, 0.04),
                                        TABLE_TOP_M + 0.001, rng.uniform(-0.6, 0.6))
        add_compound(world, "thing_a", "Box", bottom, mass=0.5, pose=bottom_pose, colour=(0.8, 0.6, 0.3, 1))
        add_compound(world, "thing_b", "Mug", top, mass=0.2, colour=(0.3, 0.5, 0.8, 1),
                     pose=Pose.from_xyz_yaw(TABLE_X + rng.uniform(-0.05, 0.05), 0.17 + rng.uniform(-0.03, 0.03),
                                            TABLE_TOP_M + 0.001, rng.uniform(-math.pi, math.pi)))
        if move == "two":
            add_compound(world, "thing_c", "Box", C.solid_box(0.05, 0.05, 0.08), mass=0.2,
                         pose=Pose.from_xyz_yaw(TABLE_X + 0.15, 0.3, TABLE_TOP_M + 0.001), colour=(0.2, 0.7, 0.2, 1))
        world.settle(0.3)
        before = capture(world, seed)
        if move in ("stack", "two"):
            bottom_height = bottom[0][1][2]
            offset = rng.uniform(-0.2, 0.2, 2) * np.array(bottom[0][1][:2]) / 2
            on_top = bottom_pose.compose(Pose.from_xyz_yaw(offset[0], offset[1], bottom_height + 0.002, 0.0))
            x, y, z = on_top.position
            set_pose(world, "thing_b", Pose.from_xyz_yaw(x, y, z, rng.uniform(-math.pi, math.pi)))
        if move == "two":
            set_pose(world, "thing_c", Pose.from_xyz_yaw(TABLE_X - 0.12, 0.32, TABLE_TOP_M + 0.001, 0.5))
        world.settle(0.5)
        return Views(before, capture(world, seed + 1), bounds_of(world))
    finally:
        world.close()


# ------------------------------------------------------------------- hanging
PEG_LENGTH_M = 0.1
PEG_Z_M = 0.26
PEG_WIDTH_M = 0.012


def _hang_item(kind: str, rng) -> tuple[list, list[tuple[float, float]]]:
    """(boxes, hang points): each hang point is the (x, z) of an aperture's inner top, item frame;
    apertures lie in the item's x-z plane, so a peg passes along the item's y axis."""
    bar = 0.012
    if kind == "ring":
        outer = float(rng.uniform(0.08, 0.12))
        return C.square_ring(outer=outer, bar=bar, thickness=0.02), [(0.0, outer - bar)]
    if kind == "hanger":
        width, height = float(rng.uniform(0.14, 0.18)), float(rng.uniform(0.11, 0.14))
        return C.hanger_frame(width=width, height=height, bar=bar, thickness=0.02), [(0.0, height + 0.05 - bar), (0.0, height - bar)]
    # a large handle: the mug turns about the peg until its centre hangs below it, and a
    # tight loop jams on the peg half way
    d, h, handle = 0.08, float(rng.uniform(0.085, 0.1)), 0.075
    return C.mug(diameter=d, height=h, handle=handle), [(d / 2 + (handle - 0.01) / 2, h - 0.02 - 0.005)]


def hanging_demo(seed: int, *, kinds=("ring", "hanger", "mug"), mounts=("table", "wall")) -> Views:
    """One demonstration: an item lying on the table is hung by an aperture on a peg of a rail.

    The rail stands on the table (``table``) or is a short strip mounted on a wall above it
    (``wall``: no foot, its bottom a little under the pegs), in turn by seed: on a strip the item
    hangs lower than the rail's bottom, so "the item's base above the rail's base", true of every
    standing rail, is shown not to be part of hanging."""
    rng = np.random.default_rng(seed)
    kind = str(kinds[seed % len(kinds)])
    boxes, hang_points = _hang_item(kind, rng)
    pegs = int(rng.integers(2, 4))
    bottom = PEG_Z_M - 0.04 if mounts[seed % len(mounts)] == "wall" else None
    rail = C.peg_rail(width=0.3, height=PEG_Z_M + 0.04 if bottom is not None else 0.3, pegs=pegs,
                      peg_length=PEG_LENGTH_M, peg_z=PEG_Z_M, bottom=bottom)
    world = SimWorld(scene_from_dict(table_scene()), seed=seed)
    try:
        rail_yaw = math.pi + float(rng.uniform(-0.35, 0.35))
        rail_pose = Pose.from_xyz_yaw(TABLE_X + 0.12, -0.12 + rng.uniform(-0.03, 0.03), TABLE_TOP_M, rail_yaw)
        add_compound(world, "thing_a", "Box", rail, mass=0.0, pose=rail_pose, colour=(0.5, 0.35, 0.2, 1))
        lying = Pose((TABLE_X - 0.05 + rng.uniform(-0.03, 0.03), 0.25, TABLE_TOP_M + 0.008),
                     tuple(_quaternion_lying(float(rng.uniform(-math.pi, math.pi)))))
        add_compound(world, "thing_b", "Mug", boxes, mass=0.15, pose=lying, colour=(0.3, 0.5, 0.8, 1))
        world.settle(0.3)
        before = capture(world, seed)
        peg_y = (int(rng.integers(0, pegs)) - (pegs - 1) / 2) * 0.3 / pegs
        hx, hz = hang_points[int(rng.integers(0, len(hang_points)))]
        along = 0.01 + float(rng.uniform(0.045, 0.055))
        contact = rail_pose.compose(Pose.from_xyz_yaw(along, peg_y, PEG_Z_M + PEG_WIDTH_M / 2, 0.0))
        item_yaw = rail_yaw + math.pi / 2          # the item's y axis along the peg
        origin = Pose.from_xyz_yaw(*contact.position, item_yaw).compose(Pose.from_xyz_yaw(-hx, 0.0, -hz + 0.001, 0.0))
        set_pose(world, "thing_b", origin)
        for _ in range(3):              # the teacher steadies the swinging item, then lets go
            world.settle(0.7)
            set_pose(world, "thing_b", world.ground_truth_pose("thing_b"))
        world.settle(0.5)
        return Views(before, capture(world, seed + 1), bounds_of(world))
    finally:
        world.close()


def _quaternion_lying(yaw: float):
    """An item frame turned to lie flat (its x-z plane on the table), then yawed."""
    half = math.pi / 4
    roll = np.array([math.sin(half), 0.0, 0.0, math.cos(half)])   # +90 degrees about x
    z = np.array(quaternion_from_yaw(yaw))
    x1, y1, z1, w1 = z
    x2, y2, z2, w2 = roll
    return (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)


# ------------------------------------------------------- scenes to do a task in
def stack_scene(seed: int, *, split: str = "test", top_wider: bool = False) -> dict:
    """A new table (a scene dict the Engine loads) with a cylinder can and a box of the ``split``'s
    sizes, apart; ``top_wider``: the can is wider than the box's top (to be refused)."""
    rng = np.random.default_rng(10_000 + seed)
    (side_lo, side_hi), (h_lo, h_hi) = BOTTOMS[split]
    sx, sy = float(rng.uniform(side_lo, side_hi)), float(rng.uniform(side_lo, side_hi) * 0.8)
    if top_wider:
        sx, sy = 0.07, 0.06
    d = 0.09 if top_wider else float(rng.uniform(0.06, 0.072))
    box = {"id": "box_1", "cls": "CerealBox", "shape": "box", "size": [round(sx, 3), round(sy, 3),
                                                                       round(float(rng.uniform(h_lo, h_hi)), 3)],
           "mass": 0.5, "colour": [0.8, 0.6, 0.3, 1.0],
           "placement": {"on": "table_1", "offset": [round(float(rng.uniform(-0.04, 0.04)), 3),
                                                     round(0.15 + float(rng.uniform(-0.03, 0.03)), 3)],
                         "yaw": round(float(rng.uniform(-0.5, 0.5)), 3)}}
    can = {"id": "can_1", "cls": "SodaCan", "shape": "cylinder", "size": [round(d, 3), round(d, 3), 0.12],
           "mass": 0.3, "colour": [0.7, 0.1, 0.1, 1.0],
           "placement": {"on": "table_1", "offset": [round(float(rng.uniform(0.0, 0.08)), 3),
                                                     round(-0.14 + float(rng.uniform(-0.03, 0.03)), 3)]}}
    return with_basket(table_scene([box, can], name=f"stack_{split}_{seed}"))


def with_basket(scene: dict) -> dict:
    """The scene with a basket beside the table (the Engine's scenes need a furniture of role home)."""
    scene["furniture"].append({"id": "basket_1", "cls": "Basket", "roles": ["home"],
                               "pose": {"x": 0.08, "y": -0.47, "yaw": math.pi / 2}, "size": [0.3, 0.44, 0.55],
                               "levels": [0.5], "board": 0.015})
    return scene


@functools.lru_cache(maxsize=16)
def cached_demonstration(task: str, seed: int, top: str | None = None):
    """A learner's ``Tracked`` demonstration (clouds pre-processed, objects found), kept for the
    process: tests of several files share the same seeded demonstrations."""
    from learn import Demonstration
    from learn.observe import track
    views = stacking_demo(seed, top=top) if task == "stack" else hanging_demo(seed)
    demo = Demonstration.from_views(views, name=f"{task} {seed}")
    return track(demo.before, demo.after, what=demo.name)


# ------------------------------------------------------- hanging in new scenes
def centred(boxes) -> tuple[list, list[float], np.ndarray]:
    """(boxes about their bounding cuboid's centre, its size, where that centre was): a scene
    file's compound item is given about its cuboid's centre."""
    low = np.min([np.asarray(c) - np.asarray(s) / 2 for c, s in boxes], axis=0)
    high = np.max([np.asarray(c) + np.asarray(s) / 2 for c, s in boxes], axis=0)
    middle = (low + high) / 2
    return ([[[round(float(v), 5) for v in np.asarray(c) - middle], [round(float(v), 5) for v in s]] for c, s in boxes],
            [round(float(v), 5) for v in high - low], middle)


def loop_tag(block: float, height: float, loop_w: float, loop_h: float, *, bar: float = 0.01) -> list:
    """A tag with a loop (a towel's or a bag's): a solid block to hold it by (``block`` wide
    along x, 0.04 along y), a rectangular loop on its top (in the x-z plane) to hang it by. Not
    among the teacher's items."""
    half = loop_w / 2
    top = height + loop_h
    return [((0.0, 0.0, height / 2), (block, 0.04, height)),
            ((0.0, 0.0, top - bar / 2), (loop_w, 0.02, bar)),
            ((-half + bar / 2, 0.0, height + loop_h / 2), (bar, 0.02, loop_h)),
            ((half - bar / 2, 0.0, height + loop_h / 2), (bar, 0.02, loop_h))]


def hang_scene(seed: int) -> dict:
    """A new table (a scene dict the Engine loads) with a peg rail and a tag with a loop standing
    apart, its narrow side to the robot; the sizes and the rail's pose are drawn by seed."""
    rng = np.random.default_rng(20_000 + seed)
    pegs = int(rng.integers(2, 4))
    # taller than the teacher's: a tag held by its block hangs with the hand well below the pegs
    rail_boxes, rail_size, rail_middle = centred(C.peg_rail(width=0.3, height=0.4, pegs=pegs,
                                                             peg_length=PEG_LENGTH_M, peg_z=0.36))
    rail_yaw = math.pi + float(rng.uniform(-0.25, 0.25))
    rail_origin = Pose.from_xyz_yaw(TABLE_X + 0.1, -0.13 + float(rng.uniform(-0.03, 0.03)), TABLE_TOP_M + 0.001,
                                    rail_yaw)
    rail_centre = rail_origin.compose(Pose.from_xyz_yaw(*rail_middle, 0.0))
    block, height = float(rng.uniform(0.045, 0.055)), float(rng.uniform(0.2, 0.23))
    loop_w, loop_h = float(rng.uniform(0.064, 0.07)), float(rng.uniform(0.065, 0.075))
    tag_boxes, tag_size, _ = centred(loop_tag(block, height, loop_w, loop_h))
    x, y, _ = rail_centre.position
    rail = {"id": "rail_1", "cls": "PegRail", "shape": "compound", "size": rail_size, "boxes": rail_boxes, "mass": 4.0,
            "colour": [0.5, 0.35, 0.2, 1.0],
            # on the table (turned by pi): its frame's offset and yaw
            "placement": {"on": "table_1", "offset": [round(TABLE_X - x, 4), round(-y, 4)],
                          "yaw": round(rail_yaw - math.pi, 4)}}
    tag = {"id": "tag_1", "cls": "LoopTag", "shape": "compound", "size": tag_size, "boxes": tag_boxes, "mass": 0.2,
           "colour": [0.3, 0.5, 0.8, 1.0],
           # the table is turned by pi: +x of its frame points to the robot
           "placement": {"on": "table_1", "offset": [round(0.08 + float(rng.uniform(-0.02, 0.02)), 4),
                                                     round(-0.16 + float(rng.uniform(-0.03, 0.03)), 4)],
                         "yaw": round(-math.pi / 2 + float(rng.uniform(-0.2, 0.2)), 4)}}
    scene = with_basket(table_scene([rail, tag], name=f"hang_{seed}"))
    # a camera facing the rail at the pegs' height: the others look down at the table and see the
    # board's front only edge-on, so a peg's root is too sparse to join it to the board
    scene["cameras"]["cam_rail"] = {"eye": [0.05, round(y, 3), round(TABLE_TOP_M + 0.45, 3)],
                                    "target": [round(x, 3), round(y, 3), round(TABLE_TOP_M + 0.3, 3)],
                                    "fov": 50, "width": 320, "height": 240}
    scene["classes"] = {"PegRail": {"parent": "Box"}, "LoopTag": {"parent": "Box"}}
    return scene
