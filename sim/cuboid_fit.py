"""Cuboid fitting for perception: a point cloud of an object's visible faces -> its box.

``fit_item`` takes the points one object shows the camera (world frame), the camera's
position and, when known, the object's class dimensions, and returns a cuboid (centre,
yaw, extents). Yaw comes from the horizontal principal axes of the points (Figure 5a),
refined to the rectangle whose edges the visible faces lie on. Which of the known
dimensions points up is read from the cloud: an item that fell over shows extents an
upright box of its size cannot have (a horizontal extent longer than either upright
side, a whole vertical extent far shorter than its height), so it is fitted lying.

The camera sees only the faces turned to it, so a known extent seen short is completed
from the end that is seen: ``cut_ends`` tells which ends of the outline something in
front hides (the robot's own links, another object, a board, the image border); a box
whose top is hidden is anchored on its seen bottom, one whose bottom is hidden on its
seen top, and otherwise it is extended away from the camera.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from core.geometry import Pose

__all__ = ["Cut", "CuboidFit", "cut_ends", "fit_cuboid", "fit_item", "principal_yaw", "refine_yaw"]

#: a seen extent within this of the known one counts as seen whole
SEEN_WHOLE_M = 0.002
#: how far the cloud may overhang an upright box of the known size (rasterisation, noise)
#: before the item is considered lying
UPRIGHT_SLACK_M = 0.02
#: a lying box must explain the cloud better than the upright one by at least this
LYING_MARGIN_M = 0.01
#: an end of the outline with at most this share of its columns hidden is seen whole
WHOLE_END_SHARE = 0.2
#: an end of the outline seen (not hidden) in at least this share of its columns is seen
SEEN_END_SHARE = 0.15
#: a horizontal axis within about 30 degrees of the image's rows runs across the image
LATERAL_COS = 0.85


@dataclass(frozen=True)
class Cut:
    """Shares of an object's outline columns whose top / bottom end something in front hides.

    ``bottom_hard`` is the share hidden by what cannot be the surface the object stands
    on (the robot, another object, the image border): a board or the floor in front of
    an item's foot, seen at a grazing angle, is nearer than the item's bottom edge
    without hiding anything of it."""

    top: float = 0.0
    bottom: float = 0.0
    bottom_hard: float = 0.0
    left: float = 0.0         # shares of the outline's rows whose left / right end is hidden
    right: float = 0.0
    #: the highest point of the possible supports that border the bottom in front (a board's
    #: top or front edge), or None: where the item stands when the board hides its foot
    support_z: float | None = None


@dataclass(frozen=True)
class CuboidFit:
    """A fitted cuboid: pose of its centre (yaw only), extents along the pose's axes, and
    which axis of the known size points up (2: upright; 0 or 1: lying on its side; the
    extents are then along the fitted yaw, across it and up)."""

    pose: Pose
    size: tuple[float, float, float]
    up_axis: int = 2


def as_cut(cut) -> Cut:
    """A ``Cut`` from a ``Cut`` or a (top, bottom) pair (every bottom cut taken as hard)."""
    if isinstance(cut, Cut):
        return cut
    top, bottom = (float(v) for v in cut)
    return Cut(top, bottom, bottom)


def principal_yaw(xy: np.ndarray) -> float:
    """Yaw of the major principal axis of the horizontal coordinates (Figure 5a)."""
    centred = xy - xy.mean(axis=0)
    eigenvalues, eigenvectors = np.linalg.eigh(np.cov(centred.T) if len(xy) > 2 else np.eye(2))
    major = eigenvectors[:, int(np.argmax(eigenvalues))]
    return math.atan2(major[1], major[0])


def refine_yaw(xy: np.ndarray, initial: float, span_deg: float = 45.0, step_deg: float = 0.5) -> float:
    """The yaw near ``initial`` whose axis-aligned rectangle around the points is smallest.

    PCA alone is pulled off by the mix of faces a camera sees (front and top of a box);
    the minimum-area rectangle of the same points locks onto the box's edges.
    """
    angles = initial + np.radians(np.arange(-span_deg, span_deg + step_deg, step_deg))
    c, s = np.cos(angles), np.sin(angles)
    u = np.outer(c, xy[:, 0]) + np.outer(s, xy[:, 1])
    v = np.outer(-s, xy[:, 0]) + np.outer(c, xy[:, 1])
    # the faces a camera sees lie on the rectangle's edges: the mean distance of the points
    # to the nearest edge (the minimum area alone is ambiguous for the two faces of a box
    # seen at a corner: the triangle they span has the same area along its hypotenuse)
    u_lo, u_hi = u.min(axis=1, keepdims=True), u.max(axis=1, keepdims=True)
    v_lo, v_hi = v.min(axis=1, keepdims=True), v.max(axis=1, keepdims=True)
    edge = np.minimum(np.minimum(u - u_lo, u_hi - u), np.minimum(v - v_lo, v_hi - v)).mean(axis=1)
    areas = (u_hi - u_lo)[:, 0] * (v_hi - v_lo)[:, 0]
    best = int(np.argmin(edge + 1e-3 * np.sqrt(areas)))
    yaw = float(angles[best])
    if (v[best].max() - v[best].min()) > (u[best].max() - u[best].min()):
        yaw += math.pi / 2          # keep the major axis first
    return yaw


def cut_ends(points: np.ndarray, mask: np.ndarray, eye, *, step: float = 0.01, robot=None, support=None) -> Cut:
    """Which ends of an object's image outline something in front of it hides.

    Per image column of ``mask``, the pixel just above its top (below its bottom) hides
    that end when it lies outside the image, belongs to the robot (``robot``: the pixels
    of the robot's own links) and is nearer to the camera, or is nearer than the object
    by more than ``step`` (a board, another item). A nearer pixel below the bottom that
    belongs to a possible support (``support``: furniture or floor pixels) does not count
    in ``Cut.bottom_hard``. Shares of the columns."""
    rows, cols = np.nonzero(mask)
    if rows.size == 0:
        return Cut()
    h = mask.shape[0]
    distance = np.linalg.norm(points - np.asarray(eye, float), axis=-1)
    robot = np.zeros(mask.shape, bool) if robot is None else np.asarray(robot, bool)
    support = np.zeros(mask.shape, bool) if support is None else np.asarray(support, bool)

    def hides(r_next: int, r: int, c: int) -> str:
        """'' (nothing in front), 'soft' (a possible support) or 'hard'."""
        if r_next < 0 or r_next >= h:
            return "hard"
        nearer = distance[r_next, c] < distance[r, c]
        if robot[r_next, c] and nearer:
            return "hard"
        if distance[r_next, c] < distance[r, c] - step:
            return "soft" if support[r_next, c] else "hard"
        return ""

    top = bottom = bottom_hard = 0
    support_z = None
    columns = np.unique(cols)
    for c in columns:
        in_column = rows[cols == c]
        r_top, r_bottom = int(in_column.min()), int(in_column.max())
        top += bool(hides(r_top - 1, r_top, c))
        below = hides(r_bottom + 1, r_bottom, c)
        bottom += bool(below)
        bottom_hard += below == "hard"
        if below == "soft":
            z = float(points[r_bottom + 1, c, 2])
            support_z = z if support_z is None else max(support_z, z)
    left, right = _side_cuts(distance, mask, robot, step)
    n = len(columns)
    return Cut(top / n, bottom / n, bottom_hard / n, left, right, support_z)


def _side_cuts(distance: np.ndarray, mask: np.ndarray, robot: np.ndarray, step: float) -> tuple[float, float]:
    """Shares of the mask's rows whose leftmost (rightmost) pixel borders something in front."""
    rows, cols = np.nonzero(mask)
    w = mask.shape[1]
    left = right = 0
    image_rows = np.unique(rows)
    for r in image_rows:
        in_row = cols[rows == r]
        for c, c_next in ((int(in_row.min()), int(in_row.min()) - 1), (int(in_row.max()), int(in_row.max()) + 1)):
            if c_next < 0 or c_next >= w:
                hidden = True
            else:
                nearer = distance[r, c_next] < distance[r, c]
                hidden = bool(robot[r, c_next] and nearer) or distance[r, c_next] < distance[r, c] - step
            if hidden and c_next < c:
                left += 1
            elif hidden:
                right += 1
    return left / len(image_rows), right / len(image_rows)


def _excess(seen: float, dim: float) -> float:
    return max(0.0, seen - dim)


def standing(seen: np.ndarray, known_size, cut: Cut) -> tuple[int, tuple[float, float], float]:
    """How the item stands: (its axis that points up, its two horizontal dims, its height).

    Each of the three ways a box can rest on a face is scored by how far the seen
    extents (major, minor, vertical) overhang it, plus, when both ends of the outline
    are seen whole, how much shorter the seen height is than the box's. Upright wins
    unless its score exceeds ``UPRIGHT_SLACK_M`` and a lying one's is lower by
    ``LYING_MARGIN_M``: a partial view never tips an upright item over."""
    sx, sy, sz = (float(v) for v in known_size)
    whole = cut.top <= WHOLE_END_SHARE and cut.bottom <= WHOLE_END_SHARE
    options = ((2, (sx, sy), sz), (0, (sy, sz), sx), (1, (sx, sz), sy))
    scores = []
    for _, (a, b), c in options:
        horizontal = min(_excess(seen[0], a) + _excess(seen[1], b), _excess(seen[0], b) + _excess(seen[1], a))
        vertical = _excess(seen[2], c) + (max(0.0, c - seen[2]) if whole else 0.0)
        scores.append(horizontal + vertical)
    best = int(np.argmin(scores))
    if scores[0] <= UPRIGHT_SLACK_M or scores[best] > scores[0] - LYING_MARGIN_M:
        best = 0
    return options[best]


def _major_first(seen: np.ndarray, a: float, b: float) -> bool:
    """Whether dimension ``a`` (else ``b``) lies along the major axis: the assignment whose
    well-seen extents match (an extent seen edge-on is short and says little, hence the
    weights)."""
    return (seen[0] * abs(seen[0] - a) + seen[1] * abs(seen[1] - b)
            <= seen[0] * abs(seen[0] - b) + seen[1] * abs(seen[1] - a))


def _vertical_centre(low: float, high: float, height: float, eye_z: float, cut: Cut) -> float:
    """Centre height of a box seen shorter than ``height``: anchored on the end that is seen."""
    if cut.top > 0.5 > cut.bottom:
        return low + height / 2          # the top is hidden (a board above, the hand): extend up
    if cut.bottom > 0.5 > cut.top:
        return high - height / 2         # the bottom is hidden: extend down
    if cut.top > 0.5 and cut.bottom_hard <= 1.0 - SEEN_END_SHARE:
        # the top is hidden, and in some columns the bottom borders nothing in front or only
        # the surface it may stand on: it stands on that surface (a board edge in front of
        # its foot hides the lowest part of it) or at the bottom that is seen
        bottom = low if cut.support_z is None or cut.bottom <= 0.5 else min(low, cut.support_z)
        return bottom + height / 2
    if cut.bottom > 0.5 and cut.top <= 1.0 - SEEN_END_SHARE:
        return high - height / 2         # likewise a top seen in some columns
    return low + height / 2 if eye_z <= (low + high) / 2 else high - height / 2


def _horizontal_centre(direction: np.ndarray, low: float, high: float, dim: float, eye_coord: float,
                       cut: Cut, right) -> float:
    """Centre along a horizontal axis (world ``direction``) of a box seen shorter than ``dim``.

    An axis that runs across the image (within ``LATERAL_COS`` of the image's right,
    ``right``) whose left or right end alone is hidden is anchored on the seen end;
    otherwise the box is extended away from the eye (the near face is the one seen)."""
    if right is not None:
        along = float(np.dot(direction, np.asarray(right, float)[:2]))
        hidden_high = (cut.right > 0.5 > cut.left) if along > 0 else (cut.left > 0.5 > cut.right)
        hidden_low = (cut.left > 0.5 > cut.right) if along > 0 else (cut.right > 0.5 > cut.left)
        if abs(along) >= LATERAL_COS and hidden_high:
            return low + dim / 2
        if abs(along) >= LATERAL_COS and hidden_low:
            return high - dim / 2
    return low + dim / 2 if eye_coord <= (low + high) / 2 else high - dim / 2


def fit_item(points: np.ndarray, eye, known_size=None, cut=Cut(), *, right=None) -> CuboidFit:
    """Bounding cuboid of a point cloud: PCA yaw, extents, the face it rests on, completion.

    ``cut`` (``cut_ends``, or a (top, bottom) pair): the shares of the outline's ends
    hidden by something in front. A vertical extent seen short is completed from the end
    that is seen (an item under a shelf board shows its bottom, not its top), else away
    from the eye; a horizontal one likewise when it runs across the image (``right``:
    the world direction of the image's right), else away from the eye (the near face is
    seen)."""
    cut = as_cut(cut)
    xy = points[:, :2]
    yaw = refine_yaw(xy, principal_yaw(xy))
    axes = np.array([[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]])
    local = xy @ axes.T                      # coordinates along (major, minor)
    low = np.array([*local.min(axis=0), points[:, 2].min()])
    high = np.array([*local.max(axis=0), points[:, 2].max()])
    seen = high - low
    eye_local = np.array([*(axes @ np.asarray(eye[:2], float)), eye[2]])
    up_axis = 2
    if known_size is None:
        size = np.maximum(seen, 0.005)
        centre = (low + high) / 2
    else:
        up_axis, (a, b), c = standing(seen, known_size, cut)
        major_first = _major_first(seen, a, b)
        dims = np.array([a, b, c]) if major_first else np.array([b, a, c])
        if up_axis == 2:
            size = np.array(known_size, float)
            if not major_first:
                yaw += math.pi / 2           # item x axis = the minor axis
        else:
            size = dims                      # lying: extents along the major axis, across, up
        centre = np.empty(3)
        for axis in range(3):
            if seen[axis] >= dims[axis] - SEEN_WHOLE_M:
                centre[axis] = (low[axis] + high[axis]) / 2
            elif axis == 2:
                centre[axis] = _vertical_centre(low[2], high[2], dims[2], eye_local[2], cut)
            else:
                centre[axis] = _horizontal_centre(axes[axis], low[axis], high[axis], dims[axis], eye_local[axis],
                                                  cut, right)
    world_xy = axes.T @ centre[:2]
    yaw = (yaw + math.pi / 2) % math.pi - math.pi / 2    # a cuboid is symmetric under a half turn
    pose = Pose.from_xyz_yaw(float(world_xy[0]), float(world_xy[1]), float(centre[2]), yaw)
    return CuboidFit(pose, tuple(float(v) for v in size), up_axis)


def fit_cuboid(points: np.ndarray, eye, known_size=None, cut=(0.0, 0.0), *, right=None
               ) -> tuple[Pose, tuple[float, float, float]]:
    """``fit_item``'s (pose, size)."""
    fit = fit_item(points, eye, known_size, cut, right=right)
    return fit.pose, fit.size
