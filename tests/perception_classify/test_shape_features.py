"""Shape features on purpose-drawn masks and clouds (seed 001's region features)."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from core.errors import PerceptionError
from perception.shape_features import (FEATURE_NAMES, cloud_features, colour_features, mask_features,
                                       normal_features, segment_features)


def disc(radius: int, size: int = 200) -> np.ndarray:
    mask = np.zeros((size, size), np.uint8)
    cv2.circle(mask, (size // 2, size // 2), radius, 1, -1)
    return mask.astype(bool)


def test_a_disc_is_round_and_its_axes_are_its_diameter():
    features = mask_features(disc(50))
    assert features["roundness"] == pytest.approx(1.0, abs=0.06)
    assert features["major_axis"] == pytest.approx(101, rel=0.03)
    assert features["minor_axis"] == pytest.approx(features["major_axis"], rel=0.01)
    assert features["eccentricity"] < 0.1
    assert features["extent"] == pytest.approx(math.pi / 4, abs=0.02)
    assert features["bbox_ratio"] == pytest.approx(1.0)


def test_a_square_fills_its_box_and_is_less_round_than_a_disc():
    mask = np.zeros((100, 100), bool)
    mask[20:60, 30:70] = True
    features = mask_features(mask)
    assert features["extent"] == 1.0
    assert features["area"] == 1600
    assert features["roundness"] == pytest.approx(math.pi / 4, abs=0.05)
    assert features["roundness"] < mask_features(disc(20))["roundness"]


def test_a_long_rectangle_is_eccentric_and_lengths_scale_with_metres_per_pixel():
    mask = np.zeros((100, 200), bool)
    mask[40:60, 20:180] = True
    pixels, metres = mask_features(mask), mask_features(mask, metres_per_pixel=0.002)
    assert pixels["eccentricity"] > 0.95
    assert pixels["bbox_ratio"] == pytest.approx(20 / 160)
    assert metres["major_axis"] == pytest.approx(pixels["major_axis"] * 0.002)
    assert metres["area"] == pytest.approx(pixels["area"] * 0.002 ** 2)
    assert metres["extent"] == pixels["extent"]


def test_the_cuboid_and_height_of_a_box_cloud():
    rng = np.random.default_rng(0)
    points = rng.uniform([-0.08, -0.03, 0.8], [0.08, 0.03, 1.04], (3000, 3))
    features = cloud_features(points, support_z=0.8)
    assert features["cuboid_0"] == pytest.approx(0.24, abs=0.01)
    assert features["cuboid_1"] == pytest.approx(0.16, abs=0.01)
    assert features["cuboid_2"] == pytest.approx(0.06, abs=0.01)
    assert features["height"] == pytest.approx(0.24, abs=0.01)


def test_the_colour_histogram_puts_red_and_grey_apart():
    red = colour_features(np.tile([200, 20, 20], (50, 1)))
    grey = colour_features(np.tile([128, 128, 128], (50, 1)))
    assert red["hue_0"] == pytest.approx(1.0) and red["grey_share"] == 0.0
    assert grey["grey_share"] == 1.0 and sum(grey[f"hue_{i}"] for i in range(12)) == 0.0


def box_front(rng, yaw: float, noise: float = 0.002) -> np.ndarray:
    """The two side faces and the top of a 12 x 7 x 18 cm box turned by ``yaw``, as a camera
    in front of it sees them, with depth noise."""
    u, v = rng.uniform(-1, 1, (2, 1500))
    faces = [np.stack([np.full_like(u, 0.06), u * 0.035, (v + 1) * 0.09], 1),
             np.stack([u * 0.06, np.full_like(u, 0.035), (v + 1) * 0.09], 1),
             np.stack([u * 0.06, v * 0.035, np.full_like(u, 0.18)], 1)]
    c, s = math.cos(yaw), math.sin(yaw)
    points = np.concatenate(faces) @ np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    return points + rng.normal(0, noise, points.shape)


def cylinder_front(rng, lying: bool, noise: float = 0.002) -> np.ndarray:
    """The half of a cylinder of radius 3.5 cm and length 18 cm a camera on +x sees."""
    angle, along = rng.uniform(-math.pi / 2, math.pi / 2, 3000), rng.uniform(0, 0.18, 3000)
    ring = np.stack([0.035 * np.cos(angle), 0.035 * np.sin(angle)], 1)
    if lying:   # axis along y: the ring is in the x-z plane
        points = np.stack([ring[:, 0], along, 0.035 + ring[:, 1]], 1)
    else:
        points = np.stack([ring[:, 0], ring[:, 1], along], 1)
    return points + rng.normal(0, noise, points.shape)


@pytest.mark.parametrize("yaw", [0.0, 0.4, 0.8])
def test_normals_tell_a_box_from_a_standing_or_lying_cylinder(yaw):
    rng = np.random.default_rng(2)
    box = normal_features(box_front(rng, yaw))
    standing, lying = normal_features(cylinder_front(rng, False)), normal_features(cylinder_front(rng, True))
    # a box's side faces are at right angles (aligned), a standing can's side turns (not aligned)
    assert box["side_alignment"] > 0.8 and standing["side_alignment"] < 0.3
    # a box on a face has few oblique normals, a lying can's top is all oblique
    assert box["oblique_share"] < 0.15 and lying["oblique_share"] > 0.4


def test_chromaticity_sets_two_reds_apart_whatever_the_shading():
    soda, soup = np.array([180, 0, 0]), np.array([200, 25, 25])
    for shade in (0.5, 1.0):
        a, b = colour_features(np.tile(soda * shade, (20, 1))), colour_features(np.tile(soup * shade, (20, 1)))
        assert a["red_share"] == pytest.approx(1.0) and b["red_share"] == pytest.approx(0.8, abs=0.01)


def test_a_segment_gives_every_named_feature():
    mask = disc(10, 40)
    rng = np.random.default_rng(1)
    vector = segment_features(mask, rng.uniform(0, 0.1, (200, 3)), np.tile([0, 0, 255], (int(mask.sum()), 1)), 0.003)
    assert vector.shape == (len(FEATURE_NAMES),) and np.all(np.isfinite(vector))


def test_an_empty_mask_is_a_named_error():
    with pytest.raises(PerceptionError, match="at least one pixel"):
        mask_features(np.zeros((10, 10), bool))
