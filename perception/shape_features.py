"""Shape features of one segmented object (seed 001, the bag classification paper).

The paper's nine region features come from a binary mask (MATLAB ``regionprops``):
area, bounding-box ratio, major and minor axis length, eccentricity, equivalent
diameter, extent, roundness and convex perimeter. A robot's camera sees an object at any
distance, so the mask features are measured in metres: ``metres_per_pixel`` (the pixel's
footprint at the object's depth) scales lengths, its square scales the area; the ratios
(extent, roundness, eccentricity, bounding-box ratio) need no scale. The cloud adds what
a depth camera gives and a grey image does not: the extents of the PCA cuboid of the
points, the object's height, a colour histogram of its pixels, and whether its surface is
flat faces or curved (from the points' normals: a white carton and a white mug, a green
tube and a green box look alike otherwise).

Every feature has a name (``FEATURE_NAMES``) and belongs to a group (``FEATURE_GROUPS``):
feature selection enumerates subsets of groups, so the 3 cuboid extents or the colour
histogram's bins are chosen or left out together.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
import open3d as o3d

from core.errors import PerceptionError

#: the paper's mask features, then the cloud's and the colour's, in the order of a feature vector
MASK_FEATURES = ("area", "bbox_ratio", "major_axis", "minor_axis", "eccentricity", "equivalent_diameter",
                 "extent", "roundness", "convex_perimeter", "perimeter")
CLOUD_FEATURES = ("cuboid_0", "cuboid_1", "cuboid_2", "height")
#: flat faces or a curved side, from the points' normals (``normal_features``)
NORMAL_FEATURES = ("side_alignment", "oblique_share")
#: the chromaticity of the mean colour: shading scales the channels alike, so their shares stay
CHROMA_FEATURES = ("red_share", "green_share", "blue_share")
HUE_BINS = 12
COLOUR_FEATURES = tuple(f"hue_{i}" for i in range(HUE_BINS)) + ("grey_share", "saturation", "value")
FEATURE_NAMES = MASK_FEATURES + CLOUD_FEATURES + COLOUR_FEATURES + NORMAL_FEATURES + CHROMA_FEATURES

#: groups chosen together by the subset search: each mask feature alone, the cuboid, the colour
FEATURE_GROUPS: dict[str, tuple[str, ...]] = {
    **{name: (name,) for name in MASK_FEATURES},
    "cuboid": ("cuboid_0", "cuboid_1", "cuboid_2"),
    "height": ("height",),
    "colour": COLOUR_FEATURES,
    "normals": NORMAL_FEATURES,
    "chroma": CHROMA_FEATURES,
}

#: saturation below which a pixel counts as grey (its hue means nothing)
GREY_SATURATION = 0.2
#: normals from the neighbours within this radius (several pixels at the camera's range: depth noise averages out)
NORMAL_RADIUS_M = 0.025
NORMAL_MAX_NN = 40
#: |normal . z| below this is a side point, between it and FLAT_UP_MIN an oblique one
SIDE_UP_MAX, FLAT_UP_MIN = 0.3, 0.9


def mask_features(mask: np.ndarray, metres_per_pixel: float = 1.0) -> dict[str, float]:
    """The paper's region features of the largest connected region of ``mask``.

    Lengths are in pixels times ``metres_per_pixel``; extent = area / axis-aligned
    bounding-box area (1 for an upright square); roundness = 4 pi area / perimeter^2
    (about 1 for a disc). Raises ``PerceptionError`` for an empty mask."""
    mask = np.asarray(mask, bool)
    if mask.ndim != 2 or not mask.any():
        raise PerceptionError(f"mask: expected a 2-D boolean array with at least one pixel set, "
                              f"got shape {mask.shape} with {int(mask.sum())} set")
    contours, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    contour = max(contours, key=cv2.contourArea)
    area = float(mask.sum())
    # the pixel chain zig-zags along a slanted edge (a disc's chain is 5 % too long): a
    # polygon within a pixel of it is the edge's length; the contour runs through pixel
    # centres, so half a pixel all round (pi) is added back
    perimeter = float(cv2.arcLength(cv2.approxPolyDP(contour, 1.0, True), True)) + math.pi
    hull = cv2.convexHull(contour)
    convex_perimeter = float(cv2.arcLength(hull, True)) + math.pi
    rows, cols = np.nonzero(mask)
    height_px = float(rows.max() - rows.min() + 1)
    width_px = float(cols.max() - cols.min() + 1)
    major, minor = _axis_lengths(rows, cols)
    eccentricity = math.sqrt(max(0.0, 1.0 - (minor / major) ** 2)) if major > 0 else 0.0
    s = float(metres_per_pixel)
    return {
        "area": area * s * s,
        "bbox_ratio": min(height_px, width_px) / max(height_px, width_px),
        "major_axis": major * s,
        "minor_axis": minor * s,
        "eccentricity": eccentricity,
        "equivalent_diameter": math.sqrt(4.0 * area / math.pi) * s,
        "extent": area / (height_px * width_px),
        "roundness": min(1.0, 4.0 * math.pi * area / (perimeter * perimeter)),
        "convex_perimeter": convex_perimeter * s,
        "perimeter": perimeter * s,
    }


def _axis_lengths(rows: np.ndarray, cols: np.ndarray) -> tuple[float, float]:
    """Major and minor axes of the ellipse with the region's second moments (regionprops:
    4 sqrt(eigenvalue), a pixel counted as a unit square, hence the 1/12)."""
    coords = np.stack([cols.astype(float), rows.astype(float)])
    if coords.shape[1] < 2:
        return 1.0, 1.0
    covariance = np.cov(coords, bias=True) + np.eye(2) / 12.0
    values = np.sort(np.linalg.eigvalsh(covariance))[::-1]
    return 4.0 * math.sqrt(max(values[0], 0.0)), 4.0 * math.sqrt(max(values[1], 0.0))


def cloud_features(points: np.ndarray, support_z: float | None = None) -> dict[str, float]:
    """Extents of the PCA cuboid of ``points`` (largest first) and the object's height:
    its top above ``support_z`` when the support plane is known, else its z span."""
    points = np.asarray(points, float).reshape(-1, 3)
    if len(points) < 3:
        raise PerceptionError(f"object cloud: expected at least 3 points, got {len(points)}")
    centred = points - points.mean(axis=0)
    _, vectors = np.linalg.eigh(centred.T @ centred)
    local = centred @ vectors
    extents = np.sort(local.max(axis=0) - local.min(axis=0))[::-1]
    top = float(points[:, 2].max())
    height = top - float(support_z) if support_z is not None else float(np.ptp(points[:, 2]))
    return {"cuboid_0": float(extents[0]), "cuboid_1": float(extents[1]), "cuboid_2": float(extents[2]),
            "height": max(0.0, height)}


def normal_features(points: np.ndarray) -> dict[str, float]:
    """Whether the points are on flat faces at right angles (a box) or on a curved side (a
    cylinder), from their normals (Open3D, unoriented: only angles mod 180 degrees used).

    ``side_alignment``: the mean resultant length of 4 x the azimuth of the side points'
    normals; a box's side faces are 90 degrees apart, so 4 x their azimuths coincide (about
    1), a standing cylinder's side normals turn through the half it shows (about 0).
    ``oblique_share``: the share of normals neither vertical nor horizontal; a box resting
    on a face has nearly none, a cylinder lying on its side many."""
    points = np.asarray(points, float).reshape(-1, 3)
    if len(points) < 3:
        raise PerceptionError(f"object cloud: expected at least 3 points, got {len(points)}")
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=NORMAL_RADIUS_M, max_nn=NORMAL_MAX_NN))
    normals = np.asarray(cloud.normals).reshape(-1, 3)
    up = np.abs(normals[:, 2])
    side = normals[up < SIDE_UP_MAX]
    if len(side):
        azimuth = np.arctan2(side[:, 1], side[:, 0])
        alignment = float(np.hypot(np.mean(np.cos(4 * azimuth)), np.mean(np.sin(4 * azimuth))))
    else:
        alignment = 1.0     # no side seen: nothing curved either
    oblique = float(np.mean((up >= SIDE_UP_MAX) & (up < FLAT_UP_MIN))) if len(up) else 0.0
    return {"side_alignment": alignment, "oblique_share": oblique}


def colour_features(rgb: np.ndarray) -> dict[str, float]:
    """A hue histogram of the coloured pixels (shares of all pixels), the grey share, the
    mean saturation and value, and the chromaticity of the mean colour (a red and a darker,
    less saturated red: a pixel's saturation is noisy in the shade, the mean's is not);
    ``rgb``: (n, 3) values in 0..255."""
    rgb = np.asarray(rgb, np.uint8).reshape(-1, 1, 3)
    if len(rgb) == 0:
        raise PerceptionError("object pixels: expected at least one RGB pixel, got none")
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV_FULL).reshape(-1, 3).astype(float)
    hue, saturation, value = hsv[:, 0] / 256.0, hsv[:, 1] / 255.0, hsv[:, 2] / 255.0
    coloured = saturation >= GREY_SATURATION
    bins = np.minimum((hue[coloured] * HUE_BINS).astype(int), HUE_BINS - 1)
    histogram = np.bincount(bins, minlength=HUE_BINS) / len(hue)
    features = {f"hue_{i}": float(share) for i, share in enumerate(histogram)}
    mean = rgb.reshape(-1, 3).astype(float).mean(axis=0)
    red, green, blue = mean / max(float(mean.sum()), 1e-9)
    features.update(red_share=float(red), green_share=float(green), blue_share=float(blue))
    features.update(grey_share=float(1.0 - coloured.mean()), saturation=float(saturation.mean()),
                    value=float(value.mean()))
    return features


def feature_vector(features: dict[str, float], names=FEATURE_NAMES) -> np.ndarray:
    """The values of ``names`` in order (a missing one is a ``PerceptionError`` naming it)."""
    missing = [name for name in names if name not in features]
    if missing:
        raise PerceptionError(f"shape features: missing {', '.join(missing)}")
    return np.array([features[name] for name in names], float)


def segment_features(mask: np.ndarray, points: np.ndarray, rgb: np.ndarray, metres_per_pixel: float,
                     support_z: float | None = None) -> np.ndarray:
    """Every feature of ``FEATURE_NAMES`` for one segment: its mask, its world points and
    the RGB values of its pixels."""
    features = {**mask_features(mask, metres_per_pixel), **cloud_features(points, support_z),
                **colour_features(rgb), **normal_features(points)}
    return feature_vector(features)
