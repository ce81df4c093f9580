"""The shape classifier's segments come from the point-cloud pipeline (``perception.image``
over ``cloud.ransac_planes`` and ``segment.dbscan``), each keeping its pixels."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from perception.cloud import ransac_planes
from perception.image import segment_image


@pytest.fixture()
def client():
    client = p.connect(p.DIRECT)
    yield client
    p.disconnect(client)


def box(client, size, position, colour):
    visual = p.createVisualShape(p.GEOM_BOX, halfExtents=[s / 2 for s in size], rgbaColor=colour,
                                 physicsClientId=client)
    return p.createMultiBody(0, -1, visual, list(position), physicsClientId=client)


def render(client, eye, target, width=320, height=240):
    view = p.computeViewMatrix(eye, target, [0, 0, 1], physicsClientId=client)
    projection = p.computeProjectionMatrixFOV(60.0, width / height, 0.05, 6.0, physicsClientId=client)
    _, _, rgb, depth, seg = p.getCameraImage(width, height, view, projection, renderer=p.ER_TINY_RENDERER,
                                             physicsClientId=client)
    shape = (height, width)
    return (np.asarray(rgb, np.uint8).reshape(height, width, 4), np.asarray(depth, float).reshape(shape),
            np.asarray(seg).reshape(shape), view, projection)


def test_a_table_is_structure_and_two_boxes_one_behind_the_other_are_two_segments(client):
    box(client, (0.6, 1.0, 0.02), (0, 0, 0.79), [0.7, 0.6, 0.5, 1])                 # the table top
    front = box(client, (0.065, 0.16, 0.24), (0.09, 0.0, 0.92), [0.95, 0.85, 0.3, 1])
    behind = box(client, (0.065, 0.16, 0.24), (-0.09, 0.12, 0.92), [0.95, 0.85, 0.3, 1])
    rgb, depth, seg, view, projection = render(client, [1.1, 0.0, 1.3], [0.0, 0.0, 0.9])
    image = segment_image(rgb, depth, view, projection)
    owners = []
    for segment in image.segments:
        # the pixel indices are the mask's, the points and colours those pixels'
        assert np.array_equal(segment.pixels, np.flatnonzero(segment.mask))
        assert len(segment.points) == len(segment.pixels) == len(segment.rgb)
        ids, counts = np.unique(seg[segment.mask], return_counts=True)
        assert counts.max() >= 0.95 * counts.sum()
        owners.append(int(ids[np.argmax(counts)]))
    assert sorted(owners) == sorted([front, behind])
    assert owners[0] == front                                  # nearest first
    assert image.segments[0].support_z == pytest.approx(0.8, abs=0.01)
    # the table's pixels are structure, the boxes' are not
    assert image.structure[seg == front].mean() < 0.05


def test_ransac_planes_are_found_one_after_another_among_what_is_left():
    rng = np.random.default_rng(0)
    floor = np.c_[rng.uniform(-1, 1, (2000, 2)), np.zeros(2000)]
    wall = np.c_[np.full(1000, 1.0), rng.uniform(-1, 1, 1000), rng.uniform(0.05, 1, 1000)]
    points = np.concatenate([floor, wall])
    planes = list(ransac_planes(points, distance_m=0.01, iterations=200, seed=0, max_planes=5, min_points=100))
    assert len(planes) == 2
    (first, inliers_1), (second, inliers_2) = planes
    assert abs(first[2]) == pytest.approx(1.0, abs=1e-3) and set(inliers_1) == set(range(2000))
    assert abs(second[0]) == pytest.approx(1.0, abs=1e-3) and set(inliers_2) == set(range(2000, 3000))
