"""Distance tables kept between processes: a stored table is the one a build makes, bit for
bit (built at a canonical configuration, whatever the arm's), building one leaves the live
simulation exactly as it was, and a broken file or an unwritable folder costs a rebuild, never
an error."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from core.paths import user_cache_dir
from motion import CollisionChecker
from motion.spheres import pair_tables, table_store
from motion.spheres.checker import SphereChecker
from sim import SimWorld
from tests.motion.conftest import park_in_front


@pytest.fixture(scope="module")
def world():
    with SimWorld("grocery") as world:
        park_in_front(world, "display_1")
        yield world


@pytest.fixture
def store(tmp_path, monkeypatch):
    """An empty store in a folder of this test, and an empty process cache."""
    monkeypatch.setattr(table_store, "_FOLDER", [tmp_path])
    monkeypatch.setattr(pair_tables, "_CACHE", {})
    return tmp_path


@pytest.fixture
def builds(monkeypatch):
    """The pairs ``build_table`` was called for."""
    calls = []
    real = pair_tables.build_table

    def counted(checker, link_a, link_b, *args, **kwargs):
        calls.append((link_a, link_b))
        return real(checker, link_a, link_b, *args, **kwargs)

    monkeypatch.setattr(pair_tables, "build_table", counted)
    return calls


def _model(world) -> SphereChecker:
    robot = world.robot
    return SphereChecker(CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=world.obstacle_bodies()))


def _joint_states(world) -> list:
    body = world.robot.body
    return [p.getJointState(body, j, physicsClientId=world.client)[:2]
            for j in range(p.getNumJoints(body, physicsClientId=world.client))]


def test_a_new_process_reads_the_tables_an_earlier_one_built(world, store, builds):
    first = {(a, b): t.values for a, b, t in _model(world).tables}
    assert builds and len(list(store.glob("*.npy"))) == len(set(builds))
    built = len(builds)
    pair_tables._CACHE.clear()  # as a new process would start
    second = {(a, b): t.values for a, b, t in _model(world).tables}
    assert len(builds) == built, "a stored table was built again"
    assert second.keys() == first.keys()
    assert all(np.array_equal(second[pair], first[pair]) for pair in first)


def test_a_table_does_not_depend_on_where_the_arm_is(world, store):
    robot = world.robot
    lower, upper = robot.arm_limits()
    tables = []
    for q in (lower + 0.3 * (upper - lower), lower + 0.7 * (upper - lower)):
        robot.set_arm_configuration(q)
        pair_tables._CACHE.clear()
        for stored in store.glob("*.npy"):
            stored.unlink()
        tables.append({(a, b): t.values for a, b, t in _model(world).tables})
    assert tables[0].keys() == tables[1].keys() and tables[0]
    assert all(np.array_equal(tables[0][pair], tables[1][pair]) for pair in tables[0])


def test_building_a_table_leaves_every_joint_as_it_was(world, store):
    robot = world.robot
    robot.set_gripper(0.06)
    world.step(10)  # joints with velocities, as in a running simulation
    before = _joint_states(world)
    exact = CollisionChecker(world.client, robot.body, robot.arm_joints, obstacles=world.obstacle_bodies())
    names = {p.getJointInfo(robot.body, j, physicsClientId=world.client)[12].decode(): j
             for j in range(p.getNumJoints(robot.body, physicsClientId=world.client))}
    link5, link7 = names["panda_link5"], names["panda_link7"]  # a pair over two planned joints (6 and 7)
    lower, upper = robot.arm_limits()
    pair_tables.build_table(exact, link5, link7, [5, 6], np.ones(7), lower, upper)
    assert _joint_states(world) == before


def test_a_broken_file_is_built_again_and_replaced(world, store, builds):
    _model(world)
    files = sorted(store.glob("*.npy"))
    files[0].write_bytes(b"not a table")
    pair_tables._CACHE.clear()
    built = len(builds)
    _model(world)
    assert len(builds) == built + 1
    assert np.load(files[0]).dtype == np.float64


def test_no_writable_folder_keeps_tables_in_memory(world, monkeypatch, tmp_path, builds):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    monkeypatch.setenv("KNOWPLAN_CACHE_DIR", str(blocker))
    assert user_cache_dir("pair_tables") is None
    monkeypatch.setattr(table_store, "_FOLDER", [None])
    monkeypatch.setattr(pair_tables, "_CACHE", {})
    assert _model(world).tables and builds
