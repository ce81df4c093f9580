"""The world generators: valid, reproducible scenes whose ground truth the
simulator agrees with (PyBullet poses, the gripper, collision-free IK from the front)."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pytest
import yaml

from motion.arm.planning import ArmPlanning
from sim import SimWorld, load_scene
from sim.generate import (
    CAUSES, SHIPPED_IDS, SITUATIONS, TABLETOP_SITUATIONS, GeneratorError, generate_store, generate_tabletop,
)
from sim.generate.common import rounded
from tmi import grasps as gr
from tmi import poses as ps
from tmi.grasps import GripperModel
from tmi.params import TmiParams

SEEDS = range(32)
GENERATORS = {"store": generate_store, "tabletop": generate_tabletop}


@lru_cache(maxsize=None)
def world(kind: str, seed: int):
    return GENERATORS[kind](seed)


def worlds(kind: str):
    return [world(kind, seed) for seed in SEEDS]


@pytest.mark.parametrize("kind", GENERATORS)
def test_same_seed_same_world_and_seeds_differ(kind):
    for seed in SEEDS:
        again = GENERATORS[kind](seed)
        assert again.data == world(kind, seed).data and again.orders == world(kind, seed).orders
    assert len({yaml.safe_dump(w.data) for w in worlds(kind)}) == len(SEEDS)


@pytest.mark.parametrize("kind", GENERATORS)
def test_data_dumps_to_a_scene_file_that_loads(kind, tmp_path):
    for w in worlds(kind)[:8]:
        path = tmp_path / f"{w.data['name']}.yaml"
        path.write_text(w.to_yaml())
        assert load_scene(path).model_dump() == w.scene.model_dump()


@pytest.mark.parametrize("kind, situations", [("store", SITUATIONS), ("tabletop", TABLETOP_SITUATIONS)])
def test_every_situation_occurs_with_its_ground_truth(kind, situations):
    seen = set()
    for w in worlds(kind):
        assert w.orders, f"seed {w.seed}: no order"
        for order in w.orders:
            seen.add(order.situation)
            assert order.achievable == (order.situation not in CAUSES)
            assert order.cause == CAUSES.get(order.situation)
            w.scene.item_by_id(order.item)  # the ordered item exists
    assert seen == set(situations)


@pytest.mark.parametrize("kind", GENERATORS)
def test_ids_are_never_the_shipped_ones_and_ordered_classes_are_unique(kind):
    for w in worlds(kind):
        ids = {f.id for f in w.scene.furniture} | {i.id for i in w.scene.items}
        assert not ids & SHIPPED_IDS
        homes = [f.id for f in w.scene.furniture if "home" in f.roles]
        assert homes == [w.home]
        classes = [i.cls for i in w.scene.items]
        for order in w.orders:
            assert classes.count(w.scene.item_by_id(order.item).cls) == 1


def test_store_layout_shelves_and_beliefs():
    directions, declared = set(), 0
    for w in worlds("store"):
        shelves = [f for f in w.scene.furniture if f.kind == "Shelf"]
        assert 1 <= sum("display" in f.roles for f in shelves) <= 3
        assert sum("storage" in f.roles for f in shelves) <= 2
        directions |= {round(f.pose.yaw / (math.pi / 2)) % 4 for f in shelves}
        for f in shelves:
            assert 0.8 <= f.size[1] <= 1.2 and 2 <= len(f.levels) <= 4
            assert 0.40 <= f.levels[0] and f.levels[-1] <= 1.30
            assert all(0.30 - 1e-9 <= b - a <= 0.40 + 1e-9 for a, b in zip(f.levels, f.levels[1:]))
        declared += bool(w.scene.classes)
        for order in w.orders:
            item = w.scene.item_by_id(order.item)
            if order.situation == "no_belief":
                assert item.believed_at is None
            elif order.situation == "wrong_belief":
                assert item.believed_at not in (None, item.placement.on, w.home)
            else:
                assert item.believed_at == item.placement.on
    assert directions == {0, 1, 2, 3}
    assert 0 < declared < len(SEEDS)


def test_bad_options_raise_generator_errors():
    with pytest.raises(GeneratorError, match="situations"):
        generate_store(0, situations=("flying",))
    with pytest.raises(GeneratorError, match="displays"):
        generate_store(0, displays=(0, 1))
    with pytest.raises(GeneratorError, match="seed"):
        generate_tabletop(-1)


def test_too_wide_targets_do_not_fit_the_gripper_and_the_others_do():
    gripper = GripperModel()
    for kind in GENERATORS:
        for w in worlds(kind):
            for order in w.orders:
                item = w.scene.item_by_id(order.item)
                assert gripper.fits(min(item.size[:2])) == (order.situation != "too_wide"), (w.seed, order)


@pytest.mark.parametrize("kind, seed", [("store", 0), ("store", 1), ("store", 2), ("tabletop", 0), ("tabletop", 1)])
def test_items_stand_where_the_scene_says_and_nothing_falls(kind, seed):
    w = world(kind, seed)
    with SimWorld(w.scene, seed=seed) as sim:
        sim.settle(1.5)  # 360 steps beyond the build's own settling
        for item in w.scene.items:
            expected = np.asarray(w.scene.item_world_pose(item).position)
            actual = np.asarray(sim.ground_truth_pose(item.id).position)
            assert np.linalg.norm(actual - expected) < 0.01, (seed, item.id, expected, actual)


# ------------------------------------------------------------ reachability (IK)
#: the base poses the engine tries in front of a furniture (tmi.poses): straight on, then
#: shifted back and sideways
BASE_SHIFTS = ((0.0, 0.0), (0.0, 0.15), (0.25, 0.0))
YAW_OFFSETS = tuple(math.radians(d) for d in (0, 16, -16))


def collision_free_grasp_ik(sim: SimWorld, item_id: str, *, ignore_items: bool) -> bool:
    """Whether some side grasp of the item has a collision-free IK solution from a base pose
    in front of its furniture (every other item ignored when ``ignore_items``: only the
    furniture and the robot itself can then be in the way)."""
    scene = sim.scene
    item = scene.item_by_id(item_id)
    host = scene.furniture_by_id(item.placement.on)
    furniture = ps.Furniture(host.id, host.world_from_furniture(), tuple(host.size), tuple(host.levels))
    pose = scene.item_world_pose(item)
    motion = ArmPlanning(sim.robot, sim)
    others = [i.id for i in scene.items if i.id != item_id] if ignore_items else []
    checker = motion.checker(exclude=[item_id, *others])
    shifts = BASE_SHIFTS if sim.robot.mobile else ((0.0, 0.0),)
    for lateral, back in shifts:
        if sim.robot.mobile:
            base = ps.base_pose_for_point(furniture, pose.position, lateral=lateral, back=back)
            sim.robot.set_base_pose(base.position[0], base.position[1], base.yaw)
        grasps = gr.synthesize_grasps(pose, item.size, motion.shoulder()[:2], shape=item.shape, object_id=item_id)
        for grasp in grasps:
            for offset in YAW_OFFSETS:
                for pitch in TmiParams().pick_pitches_rad:
                    for flip in (False, True):
                        target = gr.grasp_pose(grasp, offset, flip=flip, pitch=pitch)
                        if motion.ik(target, checker, seed=0).q is not None:
                            return True
    return False


def _sample(kind: str, situation: str, count: int):
    found = [(w, o) for w in worlds(kind) for o in w.orders if o.situation == situation]
    return found[:count]


@pytest.mark.parametrize("kind, situation, count, reachable", [
    ("store", "unreachable", 1, False), ("store", "plain", 3, True), ("tabletop", "plain", 2, True),
])
def test_reachability_agrees_with_collision_free_ik(kind, situation, count, reachable):
    sample = _sample(kind, situation, count)
    assert len(sample) == count
    for w, order in sample:
        with SimWorld(w.scene, seed=w.seed) as sim:
            # unreachable: not even with every other item out of the way
            assert collision_free_grasp_ik(sim, order.item, ignore_items=not reachable) == reachable, (w.seed, order)


def test_rounded_numbers_are_short_plain_floats():
    value = rounded(np.float64(0.1) + np.float64(0.2))
    assert value == 0.3 and type(value) is float and repr(value) == "0.3"
    assert rounded(1.23456, 2) == 1.23 and rounded(2) == 2.0
