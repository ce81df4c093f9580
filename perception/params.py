"""Every tunable of the point-cloud pipeline, with its unit in its name (CONVENTIONS 14).

Defaults are the values the tests and ``benchmarks/learning.py`` were measured with; a
``PerceptionParams.from_mapping`` override with an unknown name or a value of the wrong
kind raises ``OptionError`` naming it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from core.errors import OptionError
from core.params import with_overrides


@dataclass(frozen=True)
class PerceptionParams:
    """Pre-processing, segmentation, feature and relation tunables."""

    # ---- pre-processing (the paper's section 3.3)
    voxel_m: float = 0.005                 # voxel down-sampling edge
    outlier_neighbours: int = 16           # statistical outlier removal: neighbours looked at
    outlier_std_ratio: float = 2.5         # ... and the distance spread beyond which a point goes
    normal_radius_m: float = 0.015         # normal estimation radius (hybrid search)
    normal_max_nn: int = 24
    plane_distance_m: float = 0.004        # RANSAC inlier distance of the support plane
    plane_iterations: int = 400            # RANSAC iterations (work, not seconds)
    plane_min_up: float = 0.95             # |normal . z| of a support plane (horizontal)
    above_plane_m: float = 0.006           # points closer to the support plane than this are the plane
    seed: int = 0                          # RANSAC's random draws
    # ---- objects (section 3.4)
    cluster_eps_m: float = 0.012           # DBSCAN neighbourhood
    cluster_min_points: int = 8
    min_object_points: int = 60            # smaller clusters are noise
    # ---- tracking before -> after (sections 3.4-3.5)
    static_match_m: float = 0.008          # an after-point this close to a before-object's point is that object's
    static_fraction: float = 0.6           # fraction of an object's points found again in place: it did not move
    moved_m: float = 0.02                  # centroid displacement above which an object moved
    claim_neighbours: int = 4              # a still object's before-points looked at per after-point
    claim_close_m: float = 0.003           # an after-point this close to a still object's point is on it (voxels of one surface)
    claim_normal_min: float = 0.7          # ... and on it: |cos| between their normals at least this
    # ---- features (section 3.6)
    surface_min_up: float = 0.9            # |normal . z| of a support surface's points
    surface_band_m: float = 0.012          # a surface is within this of the object's top
    surface_min_side_m: float = 0.03       # smallest side of a support surface
    surface_min_fill: float = 0.55         # fraction of the surface's rectangle covered by points
    base_band_m: float = 0.01              # the base: points within this of the object's bottom
    hole_cell_m: float = 0.006             # occupancy grid cell of the hole detector
    hole_closing_cells: int = 1            # morphological closing (gaps of the rim it bridges)
    hole_min_area_m2: float = 0.0004       # smallest aperture (4 cm^2)
    peg_plane_distance_m: float = 0.004    # the peg's mounting plane: RANSAC inlier distance
    peg_min_length_m: float = 0.03         # a peg sticks out at least this far
    peg_max_width_m: float = 0.035         # ... and is at most this thick
    peg_min_points: int = 12
    # ---- relations (section 3.7)
    relation_margin_m: float = 0.01        # above/below: vertical gap; xy slack of the footprint test
    min_extent_m: float = 0.01             # a feature's box is at least this thick for overlap tests
    touch_m: float = 0.012                 # touching: closest points within this

    @classmethod
    def from_mapping(cls, overrides: Mapping[str, Any] | None, *, source: str = "perception params") -> "PerceptionParams":
        return with_overrides(cls, overrides, source=source, what="perception parameters", error=OptionError)


@dataclass(frozen=True)
class SegmentParams:
    """Structure-plane removal and clustering of ``perception.image.segment_image``."""

    max_range_m: float = 3.5               # farther pixels are the room, not the workspace
    plane_voxel_m: float = 0.02            # the cloud RANSAC sees is down-sampled to this
    plane_distance_m: float = 0.008        # a pixel this close to a structure plane is on it
    plane_iterations: int = 300            # RANSAC iterations per plane (work, not seconds)
    max_planes: int = 24                   # planes tried per image
    min_plane_points: int = 40             # fewer inliers (down-sampled) end the search
    piece_gap_m: float = 0.05              # inliers of a plane this close are one piece of it
    structure_min_span_m: float = 0.4      # a plane longer than this is structure (no object is)
    horizontal_min_up: float = 0.95        # |normal . z| of a support plane
    support_slack_m: float = 0.02          # a support plane may be this far above a segment's bottom
    gap_m: float = 0.01                    # DBSCAN's neighbourhood: this ...
    gap_pixels: float = 4.0                # ... plus this many pixel footprints at the objects' median depth
    cluster_min_points: int = 4            # DBSCAN's core points: this many neighbours
    min_pixels: int = 40                   # smaller regions are noise
    min_object_side_m: float = 0.015       # a region thinner than this in its second extent is an edge
    max_object_span_m: float = 0.45        # a region larger than this is structure
    in_plane_share: float = 0.8            # a region with this share of its points in a structure plane is structure
    seed: int = 0                          # RANSAC's draws

    @classmethod
    def from_mapping(cls, overrides: Mapping[str, Any] | None, *, source: str = "segment params") -> "SegmentParams":
        return with_overrides(cls, overrides, source=source, what="segmentation parameters", error=OptionError)
