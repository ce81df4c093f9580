"""Tunables of image segmentation and of the classifier's training (units in their names)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from core.errors import OptionError
from core.params import with_overrides


@dataclass(frozen=True)
class SegmentParams:
    """Structure-plane removal and region growing of ``segment_image``."""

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
    gap_m: float = 0.01                    # neighbouring pixels farther apart than this ...
    gap_pixels: float = 4.0                # ... plus this many pixel footprints are two regions
    min_pixels: int = 40                   # smaller regions are noise
    min_object_side_m: float = 0.015       # a region thinner than this in its second extent is an edge
    max_object_span_m: float = 0.45        # a region larger than this is structure
    in_plane_share: float = 0.8            # a region with this share of its points in a structure plane is structure
    seed: int = 0                          # RANSAC's draws

    @classmethod
    def from_mapping(cls, overrides: Mapping[str, Any] | None, *, source: str = "segment params") -> "SegmentParams":
        return with_overrides(cls, overrides, source=source, what="segmentation parameters", error=OptionError)
