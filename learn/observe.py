"""A demonstration's two clouds -> the same objects before and after, and what moved.

The before scene is segmented into objects (DBSCAN: they stand apart). In the after scene
an object that did not move is found again in place: most of its before-points have an
after-point within ``static_match_m`` (the camera stays put, as in the paper's section 3.5),
and it claims the after-points near its own that lie on its surface (their normals agree). What no still object claims is clustered; those
clusters are the moved objects, matched to the objects missing from their places by shape
(sorted principal extents), so a stacked or hung object is separated from its support
although the two touch. A cluster left over is a fragment of whichever object it lies nearest:
of a moved one, it joins it; of a still one (a face of it the after views see and the before
views did not), it is dropped, as that object keeps its before-points.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree

from core.errors import DemonstrationError, PerceptionError
from perception import Entity, PerceptionParams, clusters, object_entity, preprocess, segment
from perception.cloud import Cloud
from perception.entity import principal_rotation


@dataclass
class Tracked:
    """The objects before and after (same ids), the ids that moved, stage seconds."""

    before: list[Entity]
    after: list[Entity]
    moved: list[str]
    seconds: dict = field(default_factory=dict)
    name: str = "demonstration"


def shape_of(points: np.ndarray) -> np.ndarray:
    """Extents along the principal axes, largest first: the same however the object is turned."""
    local = (points - points.mean(axis=0)) @ principal_rotation(points)
    return np.sort(np.ptp(local, axis=0))[::-1]


def track(before_points: np.ndarray, after_points: np.ndarray, params: PerceptionParams = PerceptionParams(),
          *, what: str = "demonstration") -> Tracked:
    """Objects of both scenes with one id each; raises ``PerceptionError`` / ``DemonstrationError``."""
    start = time.perf_counter()
    before_cloud = _preprocess(before_points, params, f"{what}: before")
    after_cloud = _preprocess(after_points, params, f"{what}: after")
    pre = time.perf_counter() - start
    start = time.perf_counter()
    before = segment(before_cloud, params)
    if not before:
        raise PerceptionError(f"{what}: before: no object above the support plane")
    after_tree = cKDTree(after_cloud.points)
    owner = np.full(len(after_cloud.points), -1)
    still = []
    for index, obj in enumerate(before):
        distance, _ = after_tree.query(obj.points, k=1, distance_upper_bound=params.static_match_m)
        if np.isfinite(distance).mean() >= params.static_fraction:
            still.append(index)
    for index in still:
        owner[(owner < 0) & _on_surface(before[index], after_cloud, params)] = index
    # an object found again in place keeps what the before scene saw of it: the moved object
    # now hides part of it (the box top under the can), which is not a change of its shape
    after = {before[i].id: before[i] for i in still}
    missing = [i for i in range(len(before)) if i not in still]
    rest = np.flatnonzero(owner < 0)
    groups = [rest[g] for g in clusters(after_cloud.points[rest], params)]
    # what each still object claimed, to tell a left-over fragment of it from one of a moved object
    claimed = {i: after_cloud.points[owner == i] for i in still}
    moved = _match_moved(before, missing, after_cloud, groups, what, claimed)
    after.update({before[i].id: _part(after_cloud, _mask(len(owner), group), before[i].id) for i, group in moved})
    seconds = {"preprocessing": pre, "objects": time.perf_counter() - start}
    return Tracked(before, [after[o.id] for o in before], [before[i].id for i, _ in moved], seconds, what)


def _on_surface(obj: Entity, cloud: Cloud, params: PerceptionParams) -> np.ndarray:
    """Which of ``cloud``'s points lie on ``obj``'s before-surface: within ``claim_close_m`` of
    one of its points (the down-sampled points of one surface lie about that far apart), or
    within ``static_match_m`` of one whose normal agrees with theirs (``claim_normal_min``). A
    face of a moved object resting on it (a loop's bar on a peg, a can's side on a box top)
    comes as near, but meets it at an angle: it stays the moved object's. (The still object's
    own points right beside the moved one may have their normals bent by its points: the
    close ones stay the still object's whatever their normals.)"""
    distance, nearest = cKDTree(obj.points).query(cloud.points, k=params.claim_neighbours,
                                                  distance_upper_bound=params.static_match_m)
    near = np.isfinite(distance)
    if obj.normals is None or cloud.normals is None:
        return near.any(axis=1)
    agree = distance <= params.claim_close_m     # on it within the voxels' and the noise's play
    rows, cols = np.nonzero(near & ~agree)
    agree[rows, cols] = np.abs(np.einsum("ij,ij->i", obj.normals[nearest[rows, cols]],
                                         cloud.normals[rows])) >= params.claim_normal_min
    return agree.any(axis=1)


def _preprocess(points, params, what) -> Cloud:
    try:
        return preprocess(points, params)
    except PerceptionError as error:
        raise PerceptionError(f"{what}: {error}") from None


def _mask(size: int, index: np.ndarray) -> np.ndarray:
    mask = np.zeros(size, bool)
    mask[index] = True
    return mask


def _part(cloud: Cloud, mask: np.ndarray, id: str) -> Entity:
    return object_entity(cloud.points[mask], cloud.normals[mask], id)


def _match_moved(before, missing, after_cloud, groups, what, claimed=None) -> list[tuple[int, np.ndarray]]:
    """Pair each object missing from its place with a cluster of unclaimed after-points, by shape.

    Clusters left over when every missing object has one are fragments: of a moved object (a
    face the cameras saw apart from the rest), which they join, or of a still object in
    ``claimed`` (index -> the after-points it claimed), when one of those is nearer, and are
    then dropped: given to a moved object that touches the still one they would make it
    larger than it is and put the still object's surface on it."""
    if not missing and not groups:
        return []
    if groups and not missing:
        raise DemonstrationError(f"{what}: {len(groups)} object(s) appeared in the after scene that were not "
                                 f"there before; a demonstration moves objects already on the table")
    if missing and not groups:
        raise DemonstrationError(f"{what}: {len(missing)} object(s) left the workspace; a demonstration keeps "
                                 f"every object in view")
    cost = np.array([[np.linalg.norm(shape_of(before[i].points) - shape_of(after_cloud.points[g])) for g in groups]
                     for i in missing])
    rows, cols = linear_sum_assignment(cost)
    paired = {missing[r]: groups[c] for r, c in zip(rows, cols)}
    lost = [before[i].id for i in missing if i not in paired]
    if lost:
        raise DemonstrationError(f"{what}: {len(lost)} object(s) left their place and were not seen again; "
                                 f"a demonstration keeps every object in view")
    matched = {missing[r]: groups[c] for r, c in zip(rows, cols)}
    for c, group in enumerate(groups):
        if c in cols:
            continue
        nearest = _nearest_owner(after_cloud.points[group], matched, after_cloud, claimed or {})
        if nearest is not None:
            paired[nearest] = np.concatenate([paired[nearest], group])
    return sorted(paired.items())


def _nearest_owner(fragment, matched, after_cloud, claimed) -> int | None:
    """The moved object (index) whose matched cluster is nearest ``fragment`` (closest points),
    or None when a still object's claimed after-points are nearer still."""
    tree = cKDTree(fragment)

    def gap(points):
        return float(tree.query(points, k=1)[0].min()) if len(points) else np.inf

    moved_gap = {i: gap(after_cloud.points[g]) for i, g in matched.items()}
    nearest = min(moved_gap, key=lambda i: (moved_gap[i], i))
    still_gap = min((gap(points) for points in claimed.values()), default=np.inf)
    return nearest if moved_gap[nearest] <= still_gap else None
