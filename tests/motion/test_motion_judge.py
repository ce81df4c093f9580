"""The benchmark's judge (evaluation/motion/judge.py) catches an edge that grazes a board
between its free endpoints, and passes a free edge."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from evaluation.motion.judge import PathJudge, path_length_rad

PENETRATION_M = 0.002
SWING_RAD = 0.3  # joint 0 swings the hand along an arc: only its middle reaches the board


@pytest.fixture(scope="module")
def grazing(scene):
    """(judge, board, start, goal): the hand at the arc's middle sinks 2 mm into an upright board."""
    judge = PathJudge(scene.client, scene.robot, scene.joints)
    middle = scene.ready_q.copy()
    p.resetJointStatesMultiDof(scene.robot, scene.joints, [[v] for v in middle], physicsClientId=scene.client)
    hand = p.getLinkState(scene.robot, scene.grasp_link, physicsClientId=scene.client)[0]
    board = scene.box((2.0, hand[1], hand[2]), (0.005, 0.06, 0.06))
    nearest = min(p.getClosestPoints(scene.robot, board, 5.0, physicsClientId=scene.client), key=lambda pt: pt[8])
    towards_robot = np.asarray(nearest[7])  # contact normal on the board, pointing at the robot
    position = np.array([2.0, hand[1], hand[2]]) + (nearest[8] + PENETRATION_M) * towards_robot
    p.resetBasePositionAndOrientation(board, position.tolist(), (0, 0, 0, 1), physicsClientId=scene.client)
    start, goal = middle.copy(), middle.copy()
    start[0], goal[0] = -SWING_RAD, SWING_RAD
    return judge, board, start, goal, middle


def test_the_grazing_edge_has_free_ends_and_a_penetrating_middle(grazing):
    judge, board, start, goal, middle = grazing
    assert judge.collision_at(start, [board]) is None
    assert judge.collision_at(goal, [board]) is None
    assert judge.collision_at(middle, [board]) == (board, None)


def test_the_judge_refuses_the_grazing_edge(grazing, scene):
    judge, board, start, goal, _ = grazing
    before = [s[0] for s in p.getJointStates(scene.robot, scene.joints, physicsClientId=scene.client)]
    collision = judge.first_collision([start, goal], [board])
    assert collision is not None and collision.other == board and collision.edge == 0
    assert 0.3 < collision.fraction < 0.7  # near the arc's middle, not at an end
    assert not judge.valid([start, goal], [board])
    after = [s[0] for s in p.getJointStates(scene.robot, scene.joints, physicsClientId=scene.client)]
    assert np.allclose(before, after)  # the judge leaves the robot where it was


def test_checking_the_ends_alone_would_miss_it(grazing):
    judge, board, start, goal, _ = grazing
    coarse = PathJudge(judge.client, judge.body, judge.joints, step_rad=2 * SWING_RAD)
    assert coarse.valid([start, goal], [board])  # one step: only the free ends are tested


def test_the_judge_passes_a_free_edge(grazing):
    judge, board, start, _, _ = grazing
    away = start.copy()
    away[0] = -2 * SWING_RAD  # swings farther from the board
    assert judge.valid([start, away], [board], start=start, goal=away)
    assert path_length_rad([start, away]) == pytest.approx(SWING_RAD)


def test_a_path_that_misses_its_goal_is_not_valid(grazing):
    judge, board, start, _, _ = grazing
    away = start.copy()
    away[0] = -2 * SWING_RAD
    assert not judge.valid([start, away], [board], start=start, goal=start + 0.1)


def test_self_pairs_skip_links_joined_directly(grazing, scene):
    judge = grazing[0]
    parents = {j: p.getJointInfo(scene.robot, j, physicsClientId=scene.client)[16] for j in judge.links if j >= 0}
    assert judge.self_pairs
    for a, b in judge.self_pairs:
        assert parents.get(b) != a and parents.get(a) != b
