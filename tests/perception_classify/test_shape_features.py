"""Shape features on purpose-drawn masks and clouds (seed 001's region features)."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from core.errors import PerceptionError
from perception.shape_features import (FEATURE_NAMES, cloud_features, colour_features, mask_features,
                                       segment_features)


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


def test_a_segment_gives_every_named_feature():
    mask = disc(10, 40)
    rng = np.random.default_rng(1)
    vector = segment_features(mask, rng.uniform(0, 0.1, (200, 3)), np.tile([0, 0, 255], (int(mask.sum()), 1)), 0.003)
    assert vector.shape == (len(FEATURE_NAMES),) and np.all(np.isfinite(vector))


def test_an_empty_mask_is_a_named_error():
    with pytest.raises(PerceptionError, match="at least one pixel"):
        mask_features(np.zeros((10, 10), bool))
