"""The ``detector="svm"`` path of ``sim.Perception``: what the camera sees, classified.

The simulator's segmentation ids are not used to find or name objects. The RGB-D image is
segmented (``perception.image.segment_image``, the point-cloud pipeline: structure planes out, DBSCAN
regions), each segment's shape features go to the shape classifier, and the class comes
from it; a prediction below the confidence threshold is reported as class ``unknown``
(id ``unknown_<n>``), never guessed. Which *instance* of the class a segment is comes from
the KB's beliefs (``beliefs``: any object with ``individuals(cls)``, ``pose_of(id)``, ``class_of(id)``,
``ask("believed_at", id, "F")`` and ``furniture_info(id)``, as ``kb.KnowledgeBase`` has):
first the instances believed near where the segment is, then the ones whose pose is not
known yet: those believed on the furniture the segment is on, then those believed nowhere;
not a segment where the KB has seen an item of another class (that item, misclassified).
A segment no instance fits is reported unknown: the KB believes no unseen object of that
class there. So an item the KB believes elsewhere is not found by this detector (the
oracle finds it): with a classifier that errs now and then, the belief is what keeps a
misclassified segment from taking another item's name.

A segment that shows less than ``min_visible`` (the oracle's ``min_visible_fraction``) of
the pixels its fitted cuboid would cover in this image (its class's size at the fitted
pose, projected; what is out of the image or behind the robot's own links counts as seen,
as for the oracle) is an object mostly hidden behind another: it is not reported, as the
oracle does not report it. Its pose cannot be fitted from the sliver that shows (a box
behind a box of its class showed only its top strip, was fitted 6 cm too deep, and every
grasp of it was out of reach), and naming it would take an instance the KB believes
elsewhere. Not seen, it is the search's business: the planner moves what is in front of it.

A fit that passes through a support level of the map's furniture (its cuboid reaches more
than ``BOARD_CROSSING_M`` below a board's top and above it, over the board's footprint) is
no pose an item can have: the segment was cut so that the fit was completed the wrong way
(a cereal box seen only in its lower part was completed downwards through the board it
stands on, 18 cm too low, missed its own belief and took the name of the box behind it; a
juice bottle's fit sank 7 cm into its board). What the camera saw of it is real, so the
item stands on that board when its points are above it (``settle``: the fit is raised onto
the board), and under it otherwise (lowered onto the level below; with none, reported
unknown and looked at again, closer: ``tmi/actions/looking.py``). Likewise a fit floating
above the board or the item below it (cereal_box_1 seen only in its top part was completed
upwards, 10 cm above its board, and missed its belief) is lowered onto it, unless what was
seen of it would then stick out above it.

Two items one behind the other, alike in colour, can be one segment: one whose points stick
out of its class's cuboid is split at the gap between them (``split_at_gap``), or cut to its
near part when the far one is a sliver (``near_part``), and an unseen instance is given only
to a segment whose points fit in its class's cuboid (``agrees``): a class taken from a
segment of two items names no item the KB has not seen.
"""

from __future__ import annotations

import math
from dataclasses import replace

import cv2
import numpy as np
import pybullet as p

from core.geometry import Pose
from perception.classify.model import UNKNOWN, ShapeClassifier
from perception.params import SegmentParams
from perception.image import segment_image
from perception.shape_features import segment_features
from sim.cuboid_fit import cut_ends, fit_item

#: a segment this close (m) to an instance's believed position is that instance
ASSIGN_GATE_M = 0.12
#: an instance not seen yet is one on its furniture: the detection within this of its footprint
FOOTPRINT_MARGIN_M = 0.1
#: a segment more of whose pixels than this show the map's furniture is structure, not an item
MAX_FURNITURE_SHARE = 0.5
#: two items' centres are never this close: a segment here is the item seen here before
SAME_PLACE_M = 0.04
#: the order in which unseen instances are given to a segment, by where the KB believes them
#: (``_belief_rank``). One believed elsewhere is never given: naming it even after
#: the robot had looked for it there in vain, a soda can taken for a SoupCan in the storage
#: became the soup can hidden on the display, and the order failed (fulfillment seed 11)
BELIEF_RANKS = ("here", "nowhere")
#: a fitted cuboid this far (m) below a board's top and above it passes through the board
BOARD_CROSSING_M = 0.03
#: a segment whose points stick out of its class's fitted cuboid by more (m) is not of that
#: class's shape (``agrees``): it is given no unseen instance of the class
GEOMETRY_SLACK_M = 0.03
#: such a segment is two when a gap this wide (m) parts its points, each part this share of them
SPLIT_GAP_M = 0.015
MIN_PART_SHARE = 0.15


class SvmDetector:
    """Classifies the segments of the robot's camera image and names them from the KB."""

    def __init__(self, world, classifier: ShapeClassifier, beliefs, *, threshold: float | None = None,
                 min_visible: float = 0.0, params: SegmentParams = SegmentParams()):
        self.world, self.classifier, self.beliefs = world, classifier, beliefs
        self.threshold = classifier.threshold if threshold is None else float(threshold)
        self.min_visible = float(min_visible)
        self.params = params
        self.furniture_bodies = [world.body_of(f.id) for f in world.scene.furniture]
        self.boards = [beliefs.furniture_info(f.id) for f in world.scene.furniture]   # the map's levels
        classifier.check_classes({item.cls for item in world.scene.items}, scene=f"scene {world.scene.name}")

    def observe(self, view, projection, width: int, height: int):
        """(segments with their predictions, the per-pixel points, own-pixel and structure masks)."""
        _, _, rgb, depth, seg = p.getCameraImage(width, height, view, projection, renderer=p.ER_TINY_RENDERER,
                                                 physicsClientId=self.world.client)
        shape = (height, width)
        seg = np.asarray(seg).reshape(shape)
        own = seg == self.world.robot.body
        if self.world.grasped is not None:
            own |= seg == self.world.body_of(self.world.grasped)
        image = segment_image(np.asarray(rgb, np.uint8).reshape(height, width, 4),
                              np.asarray(depth, float).reshape(shape), view, projection, exclude=own,
                              params=self.params)
        furniture = np.isin(seg, self.furniture_bodies)
        segments = [s for s in image.segments if furniture[s.mask].mean() <= MAX_FURNITURE_SHARE]
        return list(zip(segments, self._classify(segments))), image, own

    def _classify(self, segments: list) -> list:
        vectors = [segment_features(s.mask, s.points, s.rgb, s.metres_per_pixel, s.support_z) for s in segments]
        return self.classifier.predict(np.array(vectors), threshold=self.threshold) if vectors else []

    def detect(self, view, projection, width: int, height: int, eye, right, known_sizes: dict):
        """[(id, cls, fit, visible share, confidence)] of the segments in view. A segment of a
        known class whose points do not fit in its cuboid (``agrees``) and that a gap parts in
        two (``split_at_gap``: two items, one behind the other) is classified and fitted as two."""
        found, image, own = self.observe(view, projection, width, height)
        camera = (view, projection, eye, right, own, image, known_sizes)
        fits = []
        for segment, prediction in found:
            fitted = self._fit(segment, prediction, camera)
            parts = (split_at_gap(segment, fitted[1]) if fitted is not None and prediction.cls != UNKNOWN
                     and not agrees(fitted[1], segment.points) else [])
            if parts:
                fitted_parts = [self._fit(part, pr, camera) for part, pr in zip(parts, self._classify(parts))]
                fits += [f for f in fitted_parts if f is not None]
            elif fitted is not None:
                fits.append(fitted)
        return self.name_fits(self._settled(fits))

    def _fit(self, segment, prediction, camera):
        """(prediction, fit, visible share, points) of a segment, None when mostly hidden."""
        view, projection, eye, right, own, image, known_sizes = camera
        size = known_sizes.get(prediction.cls) if prediction.cls != UNKNOWN else None
        cut = cut_ends(image.points, segment.mask, eye, robot=own, support=image.structure)
        fit = fit_item(segment.points, eye, size, cut=cut, right=right)
        if size and fit.up_axis != 2:
            near = near_part(segment, eye, size)
            if near is not None:
                upright = fit_item(near.points, eye, size, cut=cut, right=right)
                if upright.up_axis == 2:
                    segment, fit = near, upright
        visible = visible_share(segment.mask, own, fit, view, projection) if size else 1.0
        if visible < self.min_visible:
            return None    # mostly hidden behind something: not seen (the module docstring)
        return prediction, fit, visible, segment.points

    def _settled(self, fits: list) -> list:
        """[(prediction, fit, visible share, agrees)] with each fit of a known class ``settle``-d:
        on the boards of the map or the tops of the others; one with no pose it can have is
        unknown. ``agrees``: whether the seen points fit in the class's cuboid (``agrees``)."""
        tops = [(*fit.pose.position[:2], fit.pose.position[2] + fit.size[2] / 2) for _, fit, _, _ in fits]
        out = []
        for index, (prediction, fit, visible, points) in enumerate(fits):
            if prediction.cls == UNKNOWN:
                out.append((prediction, fit, visible, True))
                continue
            settled = settle(fit, points[:, 2], self.boards, tops[:index] + tops[index + 1:])
            if settled is None:
                prediction = replace(prediction, cls=UNKNOWN)    # no pose it can have (the docstring)
            out.append((prediction, settled or fit, visible, agrees(fit, points)))
        return out

    def name_fits(self, fits: list) -> list:
        """[(id, cls, fit, visible share, confidence)] of ``fits`` ([(prediction, fit, visible
        share)]), one per place (``one_per_place``), named from the KB (``_instances``); what no
        instance fits is ``unknown_<n>``."""
        fits = one_per_place(fits)
        names = self._instances([(f[0].cls, np.asarray(f[1].pose.position), f[3] if len(f) > 3 else True)
                                 for f in fits])
        out = []
        for (prediction, fit, visible, *_), name in zip(fits, names):
            cls = prediction.cls if name is not None else UNKNOWN
            if name is None:
                name, visible = f"{UNKNOWN}_{len(out)}", 1.0
            out.append((name, cls, fit, round(visible, 3), prediction.confidence))
        return out

    def _instances(self, detections: list[tuple]) -> list[str | None]:
        """The KB instance of each (class, position[, agrees]), or None (unknown class, no instance
        left). An unseen instance goes only to a detection whose geometry agrees with its class
        (``agrees``, default True): one the KB has seen is named by where it was seen."""
        names: list[str | None] = [None] * len(detections)
        by_class: dict[str, list[int]] = {}
        for index, (cls, *_) in enumerate(detections):
            if cls != UNKNOWN:
                by_class.setdefault(cls, []).append(index)
        seen = self._seen_items()      # looked up once, not per segment (KB queries per call, not per pair)
        for cls, indices in sorted(by_class.items()):
            instances = [i for i in self.beliefs.individuals(cls) if i != self.world.grasped]
            poses = {i: self.beliefs.pose_of(i) for i in instances}
            pairs = sorted((float(np.linalg.norm(detections[d][1] - np.asarray(poses[i].position))), d, i)
                           for d in indices for i in instances if poses[i] is not None)
            taken: set[str] = set()
            for distance, d, i in pairs:   # nearest belief first
                if distance <= ASSIGN_GATE_M and names[d] is None and i not in taken:
                    names[d] = i
                    taken.add(i)
            unposed = [i for i in instances if poses[i] is None]
            believed = {i: self._believed_furniture(i) for i in unposed}
            left = [d for d in indices if names[d] is None and (len(detections[d]) < 3 or detections[d][2])
                    and not _where_another_is(seen, cls, detections[d][1])]
            ranks = {(d, i): _belief_rank(believed[i], detections[d][1]) for d in left for i in unposed}
            # then instances not seen yet: believed on the furniture the segment is on, then
            # believed nowhere (before: in name order, and a can believed nowhere took the name
            # of the one believed in the storage, where the robot saw it first)
            for rank in BELIEF_RANKS:
                for d in left:
                    fitting = [i for i in unposed if names[d] is None and ranks[d, i] == rank]
                    if fitting:
                        names[d] = fitting[0]
                        unposed.remove(fitting[0])
        return names

    def _seen_items(self) -> dict[str, tuple[str, np.ndarray]]:
        """Every item the KB has a pose of (not the held one): id -> (class, position)."""
        seen = {}
        for item in self.beliefs.individuals("Item"):
            pose = self.beliefs.pose_of(item) if item != self.world.grasped else None
            if pose is not None:
                seen[item] = (self.beliefs.class_of(item), np.asarray(pose.position, float))
        return seen

    def _believed_furniture(self, instance: str) -> dict | None:
        """The ``furniture_info`` of where the KB believes ``instance`` is stocked, or None."""
        rows = self.beliefs.ask("believed_at", instance, "F")
        return self.beliefs.furniture_info(rows[0]["F"]) if rows else None


def _where_another_is(seen: dict, cls: str, position: np.ndarray) -> bool:
    """Whether an item of another class was seen at ``position`` (within ``SAME_PLACE_M``):
    then the segment is that item, taken for a ``cls`` from this side, not a new one (a
    coffee can seen as a SoupCan took the name of the soup can believed on the display,
    and the robot moved the coffee can aside for it until the replan limit)."""
    return any(other_cls != cls and float(np.linalg.norm(where - position)) <= SAME_PLACE_M
               for other_cls, where in seen.values())


def agrees(fit, points: np.ndarray) -> bool:
    """Whether ``points`` (a segment's) fit in the cuboid ``fit`` of its class: their extents
    along the fit's axes exceed its size by at most ``GEOMETRY_SLACK_M``. A segment of two
    items (a juice bottle and the snack can behind it, 0.16 m across) taken for a CerealBox
    (0.065 m across as fitted) does not, and is named no unseen cereal box."""
    yaw = fit.pose.yaw
    axes = np.array([[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]])
    local = points[:, :2] @ axes.T
    seen = [*np.ptp(local, axis=0), float(np.ptp(points[:, 2]))]
    return all(extent - float(size) <= GEOMETRY_SLACK_M for extent, size in zip(seen, fit.size))


def split_at_gap(segment, fit) -> list:
    """The two parts of ``segment`` on either side of the widest gap of its points along one of
    ``fit``'s horizontal axes, when that gap is at least ``SPLIT_GAP_M`` and each part holds
    ``MIN_PART_SHARE`` of the points; else []. Two cereal boxes one behind the other, 2 cm
    apart, seen from the side are one segment 0.34 m deep (fulfillment seeds 2 and 3)."""
    points = segment.points
    best = None
    for angle in (fit.pose.yaw, fit.pose.yaw + math.pi / 2):
        along = points[:, :2] @ np.array([math.cos(angle), math.sin(angle)])
        order = np.argsort(along)
        gaps = np.diff(along[order])
        if len(gaps) == 0:
            continue
        i = int(np.argmax(gaps))
        small = min(i + 1, len(order) - i - 1)
        if gaps[i] >= SPLIT_GAP_M and small >= MIN_PART_SHARE * len(order) and (best is None or gaps[i] > best[0]):
            best = (float(gaps[i]), order[: i + 1], order[i + 1:])
    if best is None:
        return []
    return [_part(segment, np.sort(index)) for index in best[1:]]


def near_part(segment, eye, size):
    """The part of ``segment`` within its class's largest horizontal side (plus
    ``GEOMETRY_SLACK_M``) of its point nearest ``eye`` along the line of sight, when the rest
    holds some of its points; else None. A box seen from the side with a sliver of the box
    behind it is deeper than it stands wide and was fitted lying, so that nothing could hide
    behind it (fulfillment seed 2): the near part is the box, upright."""
    direction = np.asarray(segment.centre[:2], float) - np.asarray(eye[:2], float)
    direction /= max(float(np.linalg.norm(direction)), 1e-9)
    along = segment.points[:, :2] @ direction
    index = np.flatnonzero(along <= along.min() + max(float(size[0]), float(size[1])) + GEOMETRY_SLACK_M)
    if len(index) == len(along) or len(index) < (1.0 - MIN_PART_SHARE) * len(along):
        return None
    return _part(segment, index)


def _part(segment, index: np.ndarray):
    """The segment of the points ``index`` of ``segment``."""
    mask = np.zeros(segment.mask.size, bool)
    mask[segment.pixels[index]] = True
    return replace(segment, mask=mask.reshape(segment.mask.shape), pixels=segment.pixels[index],
                   points=segment.points[index], rgb=segment.rgb[index])


def one_per_place(fits: list) -> list:
    """``fits`` ([(prediction, fit, visible share)]) without those that stand where another
    one of them does (centres within ``SAME_PLACE_M`` across, heights overlapping): one item
    seen as two segments (a cereal box cut in two by what is in front of it gave a second
    fit 10 cm above the first, named as the unseen box behind it). A recognised one is kept
    before one of class unknown, then the most visible."""
    kept: list[int] = []     # the recognised first, then the most visible
    for index in sorted(range(len(fits)), key=lambda i: (fits[i][0].cls == UNKNOWN, -fits[i][2])):
        fit = fits[index][1]
        position, half = np.asarray(fit.pose.position, float), float(fit.size[2]) / 2
        if not any(float(np.linalg.norm(position[:2] - np.asarray(fits[k][1].pose.position[:2]))) <= SAME_PLACE_M
                   and abs(position[2] - float(fits[k][1].pose.position[2])) < half + float(fits[k][1].size[2]) / 2
                   for k in kept):
            kept.append(index)
    return [fits[i] for i in sorted(kept)]


def settle(fit, seen_z: np.ndarray, furniture: list[dict], tops: list = ()):
    """``fit`` where it can stand, over the footprint of one of ``furniture`` (their
    ``furniture_info``); elsewhere unchanged. ``seen_z``: the heights of its seen points.

    A fit through a support level (more than ``BOARD_CROSSING_M`` below the level's top and as
    far above it) is raised onto it when the seen points (their median) are above it, else
    lowered onto the level below; None when there is none (no pose the item can have). A fit
    floating more than ``BOARD_CROSSING_M`` above the highest support below it (a level, or
    one of ``tops``: (x, y, z) of the tops of the other items seen) is lowered onto it, unless
    its seen points would then stick out above it (it stands on something not seen)."""
    position = np.asarray(fit.pose.position, float)
    half_height = float(fit.size[2]) / 2
    bottom, top = position[2] - half_height, position[2] + half_height
    for info in furniture:
        local = _local(info["pose"], position)
        if abs(local[0]) > info["size"][0] / 2 or abs(local[1]) > info["size"][1] / 2:
            continue
        levels = sorted(float(z) for z in info["levels"])
        crossed = [z for z in levels if bottom < z - BOARD_CROSSING_M and top > z + BOARD_CROSSING_M]
        if crossed:
            under = [z for z in crossed if z <= float(np.median(seen_z))]   # boards the points are above
            below = [level for level in levels if level < crossed[0]]
            if not under and not below:
                return None
            z = under[-1] if under else below[-1]      # else seen under the lowest board crossed
        else:
            supports = [z for z in levels if z <= bottom + BOARD_CROSSING_M]
            supports += [t[2] for t in tops if t[2] <= bottom + BOARD_CROSSING_M
                         and float(np.linalg.norm(np.asarray(t[:2]) - position[:2])) <= 2 * SAME_PLACE_M]
            if not supports or bottom - max(supports) <= BOARD_CROSSING_M:
                return fit
            z = max(supports)
            if float(np.max(seen_z)) > z + 2 * half_height + BOARD_CROSSING_M:
                return fit                              # lowered, its seen top would stick out
        pose = Pose.from_xyz_yaw(float(position[0]), float(position[1]), z + half_height, fit.pose.yaw)
        return replace(fit, pose=pose)
    return fit


def _belief_rank(furniture: dict | None, position: np.ndarray) -> str:
    """Where an unseen instance believed on ``furniture`` (its ``furniture_info``, None: no
    belief) is against ``position``: "here" (over that furniture's footprint, within
    ``FOOTPRINT_MARGIN_M``), "nowhere" (no belief) or "elsewhere"."""
    if furniture is None:
        return "nowhere"
    local = _local(furniture["pose"], position)
    depth, width = furniture["size"][0], furniture["size"][1]
    inside = abs(local[0]) <= depth / 2 + FOOTPRINT_MARGIN_M and abs(local[1]) <= width / 2 + FOOTPRINT_MARGIN_M
    return "here" if inside else "elsewhere"


def visible_share(mask: np.ndarray, own: np.ndarray, fit, view, projection) -> float:
    """The share of the pixels the cuboid ``fit`` covers in the image (clipped to it) that
    ``mask`` shows or the robot's own links (``own``) hide; 1 for a cuboid not in front of
    the camera. (A cylinder's cuboid covers a little more than the cylinder: about 0.7 of
    an unhidden can is seen, well above the oracle's 0.3.)"""
    h, w = mask.shape
    sx, sy, sz = (float(v) / 2 for v in fit.size)
    corners = np.array([[x, y, z, 1.0] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
    clip = (np.asarray(projection, float).reshape(4, 4).T @ np.asarray(view, float).reshape(4, 4).T
            @ fit.pose.matrix() @ corners.T).T
    if np.any(clip[:, 3] <= 1e-6):
        return 1.0
    ndc = clip[:, :2] / clip[:, 3:4]
    pixels = np.stack([(ndc[:, 0] + 1.0) * w / 2.0, (1.0 - ndc[:, 1]) * h / 2.0], axis=1)
    covered = np.zeros((h, w), np.uint8)
    cv2.fillConvexPoly(covered, cv2.convexHull(np.round(pixels).astype(np.int32)), 1)
    covered = covered.astype(bool)
    expected = int(covered.sum())
    if expected == 0:
        return 1.0
    return float((covered & (mask | own)).sum()) / expected


def _local(pose, position) -> np.ndarray:
    """``position`` in the frame of ``pose`` (a furniture's footprint centre and yaw)."""
    matrix = pose.matrix()
    return matrix[:3, :3].T @ (np.asarray(position, float) - matrix[:3, 3])
