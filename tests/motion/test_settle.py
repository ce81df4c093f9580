"""A believed item pose a centimetre inside a shelf's back wall (perception noise) is carried as
if out of it (``motion.arm.settle.settled_pose``); a deeper overlap, or one with a movable
body, is left as it is; the item's body is put back where it stood."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from core.geometry import Pose
from motion.arm.settle import settled_pose

UPRIGHT = (0.0, 0.0, 0.0, 1.0)


@pytest.fixture()
def world():
    client = p.connect(p.DIRECT)

    def box(position, half, mass):
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
        return p.createMultiBody(mass, shape, basePosition=position, physicsClientId=client)

    wall = box((-0.19, 0.0, 0.5), (0.01, 0.5, 0.5), 0.0)      # inner face at x = -0.18
    board = box((0.0, 0.0, 0.14), (0.2, 0.5, 0.01), 0.0)      # top at z = 0.15
    item = box((0.5, 0.5, 0.5), (0.08, 0.03, 0.12), 0.35)     # stands elsewhere in truth
    yield client, wall, board, item, box
    p.disconnect(client)


def _position(client, body):
    return np.asarray(p.getBasePositionAndOrientation(body, physicsClientId=client)[0])


def test_an_item_believed_inside_the_back_wall_is_moved_out_of_it(world):
    client, wall, board, item, _ = world
    believed = Pose((-0.112, 0.0, 0.272), UPRIGHT)           # back face at -0.192: 12 mm in the wall
    settled = settled_pose(client, item, believed, [wall, board], max_depth_m=0.02)
    x, y, z = settled.position
    assert -0.100 <= x <= -0.097                            # 12 mm (and the clearance) forward
    assert y == pytest.approx(0.0, abs=1e-6)
    assert 0.270 <= z <= 0.275                              # off the board below, not lifted
    assert np.allclose(_position(client, item), (0.5, 0.5, 0.5))  # the body is back where it stood
    p.resetBasePositionAndOrientation(item, settled.position, UPRIGHT, physicsClientId=client)
    assert not p.getClosestPoints(item, wall, 0.0, physicsClientId=client)


def test_an_item_believed_into_the_board_below_is_moved_up(world):
    client, wall, board, item, _ = world
    settled = settled_pose(client, item, Pose((0.0, 0.0, 0.265), UPRIGHT), [wall, board], max_depth_m=0.02)
    assert 0.270 < settled.position[2] < 0.2725 and settled.position[0] == pytest.approx(0.0, abs=1e-6)


def test_a_deep_overlap_is_not_noise_and_is_left_alone(world):
    client, wall, board, item, _ = world
    believed = Pose((-0.15, 0.0, 0.272), UPRIGHT)            # 5 cm inside the wall
    assert settled_pose(client, item, believed, [wall, board], max_depth_m=0.02) == believed


def test_a_movable_neighbour_is_not_a_wall(world):
    client, wall, board, item, box = world
    neighbour = box((0.1, 0.0, 0.272), (0.03, 0.03, 0.12), 0.2)
    believed = Pose((0.0, 0.0, 0.273), UPRIGHT)              # 1 cm into the neighbour only
    assert settled_pose(client, item, believed, [wall, board, neighbour], max_depth_m=0.02) == believed
