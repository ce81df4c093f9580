"""Lower bounds of the clearance report, from the sphere model: cheaper steps for certification.

Certification (``motion.certify``) advances along an edge by the clearance at
each step; a clearance query to PyBullet (the whole robot against every obstacle within
10 cm, and every self pair) costs 1.5-3 ms, and it made 80-90 % of a front query's time.
Any *lower bound* of each distance is as good a certificate, only with shorter steps: a
step bounded by a smaller slack is still proven. The sphere model gives such bounds in
one compiled call (tens of microseconds): every point of a link's collision geometry lies
in its spheres (``spheres_build``), the held object in its box cells, the obstacles in
their primitives (``primitives``), so the distance between two sets of spheres, or from
spheres to a primitive, is at most the distance between what they hold; a wrist pair's
distance table is a lower bound in each of its cells (``pair_tables``).
``MotionParams.sphere_bound_pad_m`` more is taken off for PyBullet's own shape margins.

What it cannot give: an exact distance where spheres bulge close to an obstacle. There
certification asks PyBullet (``certify_edge``'s ``bounds``), so an edge is never refused
on a sphere bound, and the blocking obstacles it reports are PyBullet's.
"""

from __future__ import annotations

import numpy as np
import pybullet as p

from motion.spheres import kernel
from motion.spheres.speed import body_speeds, least_stretch, stretch
from motion.params import DEFAULT
from motion.spheres.numba_cache import compiled
from motion.spheres.table_lookup import table_value
from motion.spheres.kernel import (BOUND_RADIUS, BOUNDS, CENTRES, FRAMES, GROUP_FRAME, HULL_COUNT,
                                           HULL_PLANES, HULL_VERTICES, LOCAL, PAIR_A, PAIR_B, PLANE_COUNT, PRIM_CENTRE,
                                           PRIM_CYLINDER, PRIM_HALF, PRIM_RADIUS, PRIM_ROTATION, RADIUS, SPHERE_COUNT,
                                           TABLE_COLUMNS, TABLE_LOWER, TABLE_OFFSET, TABLE_SHAPE, TABLE_STEP,
                                           TABLE_RATE, TABLE_VALUES, WORK, slot_view, slot_width, place, prepare, signed_distance)

__all__ = ["SphereBounds", "sphere_bounds"]

# Read inside the compiled kernels below, where numba freezes globals at compile time: they
# stay module constants, not ``MotionParams`` fields, so the kernels compile as they are.
HULL_BELOW_M = 0.03  # a sphere bound under this is tried with the hulls too (spheres bulge up to ~3 cm)
HULL_PAD_M = 0.004  # taken off a hull bound: PyBullet's margins (1 mm per convex shape) and more
FAR = 1e9  # the bound of a pair that is never checked


@compiled
def bounded_step(q, floats, ints, scratch, pad, coarse, near, starts, rows, rates, margins, distances, out,
                 nearest, rough_step, dq, target_group, target_stop, accels, speeds) -> bool:
    """Lower bounds of the targets' distances at ``q`` (a target: a body or pair of a report),
    reduced to one advancement step. Target t's distance is the least bound of its rows
    ``rows[starts[t]:starts[t + 1]]``: r >= 0 group ``r // P`` against primitive ``r % P``,
    r < 0 pair ``-r - 1`` (the sphere pairs, then the tables). ``out``: the fraction of the
    edge proven free (least ``(distance - margin) / rate`` of the targets that move), the
    least slack ``distance - margin`` of those, the least distance of all; ``distances``: each
    target's. Spheres are only tried for a target whose coarse bound could set the step or
    leaves less than ``near`` slack (elsewhere its coarse bound stands: looser, still a
    bound). False (nothing written) when ``q`` is outside the joint limits. ``scratch`` (one
    float per row) is left holding each row's coarse bound; ``nearest`` and ``rough_step``
    (one per target) are scratch too. A step is ``motion_speed.stretch`` of a target's slack:
    ``speeds`` is left holding each target's speed at ``q`` along the edge ``dq``
    (``body_speeds`` of ``target_group``/``target_stop``), ``accels`` bounds how fast those change."""
    if not prepare(q, floats, ints):
        return False
    targets = starts.shape[0] - 1
    _coarse_rows(q, floats, ints, coarse, starts, rows, scratch, nearest, distances)
    body_speeds(dq, floats, ints, target_group, target_stop, speeds)
    for t in range(targets):
        distances[t] -= pad
        rough_step[t] = stretch(distances[t] - margins[t], rates[t], speeds[t], accels[t]) if rates[t] > 0.0 else FAR
    step, least = FAR, FAR
    for t in np.argsort(rough_step):  # the targets that may set the step first
        if rates[t] <= 0.0:
            continue
        if rough_step[t] < step or distances[t] - margins[t] < near:  # else its bound cannot matter
            distance = _fine_bound(floats, ints, rows[nearest[t]], scratch[nearest[t]], coarse, pad)
            for j in range(starts[t], starts[t + 1]):
                if j != nearest[t] and scratch[j] - pad < distance:  # else it cannot be the least
                    distance = min(distance, _fine_bound(floats, ints, rows[j], scratch[j], coarse, pad))
            distances[t] = distance
        slack = distances[t] - margins[t]
        least, step = min(least, slack), min(step, stretch(slack, rates[t], speeds[t], accels[t]))
    out[0], out[1], out[2] = step, least, np.min(distances) if targets else FAR
    return True


@compiled
def _coarse_rows(q, floats, ints, coarse, starts, rows, scratch, nearest, distances):
    """Each row's first lower bound into ``scratch`` (bounding spheres; where those are under
    ``coarse``, the bounding sphere against the primitive itself; a table's value, which is
    final), each target's least into ``distances`` and its row into ``nearest``. The arrays
    are viewed once here: a view costs ~0.1 us, as much as a row's bound."""
    bounds, bound_radius = slot_view(floats, ints, BOUNDS), slot_view(floats, ints, BOUND_RADIUS)
    centre, prim_radius = slot_view(floats, ints, PRIM_CENTRE), slot_view(floats, ints, PRIM_RADIUS)
    rotation, half, cylinder = slot_view(floats, ints, PRIM_ROTATION), slot_view(floats, ints, PRIM_HALF), slot_view(ints, ints, PRIM_CYLINDER)
    pair_a, pair_b = slot_view(ints, ints, PAIR_A), slot_view(ints, ints, PAIR_B)
    columns, shape, offset = slot_view(ints, ints, TABLE_COLUMNS), slot_view(ints, ints, TABLE_SHAPE), slot_view(ints, ints, TABLE_OFFSET)
    values, lower, step = slot_view(floats, ints, TABLE_VALUES), slot_view(floats, ints, TABLE_LOWER), slot_view(floats, ints, TABLE_STEP)
    rate = slot_view(floats, ints, TABLE_RATE)
    primitives, sphere_pairs = prim_radius.shape[0], pair_a.shape[0]
    for t in range(starts.shape[0] - 1):  # bounding spheres first: cheap, and they order the fine work
        nearest[t] = starts[t]
        distance = FAR
        for j in range(starts[t], starts[t + 1]):
            row = rows[j]
            if row >= 0:  # the bounding spheres of the group and the primitive, then the primitive itself
                g, k = row // primitives, row % primitives
                dx, dy, dz = bounds[3 * g] - centre[3 * k], bounds[3 * g + 1] - centre[3 * k + 1], bounds[3 * g + 2] - centre[3 * k + 2]
                bound = (dx * dx + dy * dy + dz * dz) ** 0.5 - bound_radius[g] - prim_radius[k]
                if bound < coarse:
                    bound = max(bound, _box_distance(dx, dy, dz, rotation, half, k, cylinder[k] != 0) - bound_radius[g])
            elif -row - 1 < sphere_pairs:  # the bounding spheres of a pair
                a, b = pair_a[-row - 1], pair_b[-row - 1]
                dx, dy, dz = bounds[3 * a] - bounds[3 * b], bounds[3 * a + 1] - bounds[3 * b + 1], bounds[3 * a + 2] - bounds[3 * b + 2]
                bound = (dx * dx + dy * dy + dz * dz) ** 0.5 - bound_radius[a] - bound_radius[b]
            else:
                bound = table_value(q, -row - 1 - sphere_pairs, columns, shape, offset, values, lower, step, rate)
            scratch[j] = bound
            if bound < scratch[nearest[t]]:
                nearest[t] = j
            distance = min(distance, bound)
        distances[t] = distance


@compiled
def _box_distance(dx, dy, dz, rotation, half, k, cylinder) -> float:
    """``sphere_kernel.signed_distance`` of primitive ``k`` for the offset (dx, dy, dz) from its
    centre, read in place (slices of the arrays would cost more than the arithmetic)."""
    r = 9 * k
    lx = dx * rotation[r] + dy * rotation[r + 3] + dz * rotation[r + 6]
    ly = dx * rotation[r + 1] + dy * rotation[r + 4] + dz * rotation[r + 7]
    lz = dx * rotation[r + 2] + dy * rotation[r + 5] + dz * rotation[r + 8]
    if cylinder:
        q0, q1 = (lx * lx + ly * ly) ** 0.5 - half[3 * k], -1e9
    else:
        q0, q1 = abs(lx) - half[3 * k], abs(ly) - half[3 * k + 1]
    q2 = abs(lz) - half[3 * k + 2]
    outside = (max(q0, 0.0) ** 2 + max(q1, 0.0) ** 2 + max(q2, 0.0) ** 2) ** 0.5
    return outside + min(max(q0, max(q1, q2)), 0.0)


@compiled
def _fine_bound(floats, ints, row, rough, coarse, pad) -> float:
    """The row's bound from its spheres (``rough``: its coarse bound, kept where it is
    ``coarse`` or more), less ``pad`` for PyBullet's shape margins, then, where that is under
    ``HULL_BELOW_M``, from the hulls' separating axes (less ``HULL_PAD_M``) when wider; a
    table's value as it is."""
    pair_a, pair_b = slot_view(ints, ints, PAIR_A), slot_view(ints, ints, PAIR_B)
    if row < 0 and -row - 1 >= pair_a.shape[0]:
        return rough  # PyBullet's own distance at the cell, less the cell's slack
    if rough >= coarse:
        return rough - pad
    if row < 0:
        a, b = pair_a[-row - 1], pair_b[-row - 1]
        bound = max(rough, _spheres_apart(floats, ints, a, b)) - pad
        if bound >= HULL_BELOW_M:
            return bound
        return max(bound, kernel.hulls_gap(floats, ints, a, b, bound + HULL_PAD_M, FAR) - HULL_PAD_M)
    primitives = slot_view(floats, ints, PRIM_RADIUS).shape[0]
    g, k = row // primitives, row % primitives
    rotation, centre = slot_view(floats, ints, PRIM_ROTATION), slot_view(floats, ints, PRIM_CENTRE)
    half, cylinder = slot_view(floats, ints, PRIM_HALF), slot_view(ints, ints, PRIM_CYLINDER)
    centres, radius = slot_view(floats, ints, CENTRES), slot_view(floats, ints, RADIUS)
    counts, kw = slot_view(ints, ints, SPHERE_COUNT), slot_width(ints, LOCAL, 1)
    rot, cen, hal, cyl = rotation[9 * k:9 * k + 9], centre[3 * k:3 * k + 3], half[3 * k:3 * k + 3], cylinder[k] != 0
    place(floats, ints, g)
    fine = FAR
    for s in range(counts[g]):
        o = 3 * (g * kw + s)
        fine = min(fine, signed_distance(centres[o], centres[o + 1], centres[o + 2], rot, cen, hal, cyl)
                   - radius[g * kw + s])
    bound = max(rough, fine) - pad  # both are lower bounds
    if bound >= HULL_BELOW_M:
        return bound
    frames, group_frame = slot_view(floats, ints, FRAMES), slot_view(ints, ints, GROUP_FRAME)
    vertices, planes = slot_view(floats, ints, HULL_VERTICES), slot_view(floats, ints, HULL_PLANES)
    vw, hw = 3 * slot_width(ints, HULL_VERTICES, 1), 4 * slot_width(ints, HULL_PLANES, 1)
    gap = kernel.hull_gap_to_primitive(frames[12 * group_frame[g]:12 * group_frame[g] + 12], vertices[vw * g:vw * (g + 1)],
                                       slot_view(ints, ints, HULL_COUNT)[g], planes[hw * g:hw * (g + 1)],
                                       slot_view(ints, ints, PLANE_COUNT)[g], rot, cen, hal, cyl, bound + HULL_PAD_M, FAR,
                                       slot_view(floats, ints, WORK))
    return max(bound, gap - HULL_PAD_M)


@compiled
def _spheres_apart(floats, ints, a, b) -> float:
    """The least distance between the spheres of groups ``a`` and ``b`` (a lower bound of theirs)."""
    bounds, bound_radius, centres = slot_view(floats, ints, BOUNDS), slot_view(floats, ints, BOUND_RADIUS), slot_view(floats, ints, CENTRES)
    radius, counts, kw = slot_view(floats, ints, RADIUS), slot_view(ints, ints, SPHERE_COUNT), slot_width(ints, LOCAL, 1)
    place(floats, ints, a)
    place(floats, ints, b)
    fine = FAR
    for i in range(counts[a]):
        oa = 3 * (a * kw + i)
        ex, ey, ez = centres[oa] - bounds[3 * b], centres[oa + 1] - bounds[3 * b + 1], centres[oa + 2] - bounds[3 * b + 2]
        if (ex * ex + ey * ey + ez * ez) ** 0.5 - radius[a * kw + i] - bound_radius[b] >= fine:
            continue  # this sphere is farther from b's bound than the best pair found
        for j in range(counts[b]):
            ob = 3 * (b * kw + j)
            ex, ey, ez = centres[oa] - centres[ob], centres[oa + 1] - centres[ob + 1], centres[oa + 2] - centres[ob + 2]
            fine = min(fine, (ex * ex + ey * ey + ez * ez) ** 0.5 - radius[a * kw + i] - radius[b * kw + j])
    return fine


class SphereBounds:
    """Lower bounds of the exact checker's clearance report, reduced to one advancement step.

    ``targets()`` names what a report holds, as ``(kind, key)``: ("links", link), ("held",
    None), ("pairs", (a, b)), ("held_links", link); ``step(q, rates, margins, ...)`` bounds
    each target's distance at ``q`` (PyBullet measuring the near ones) and returns (fraction
    of the edge proven free, stuck obstacles, least distance) for the targets' ``rates``
    (metres per unit of edge) and ``margins``. A checked pair of moving links the model
    proved apart everywhere is not a target.

    ``model``: a ``SphereChecker``; its layout is re-read after each ``refresh()``. ``targets()``
    is None where no bound holds (the unmoving links touch an obstacle, or a checked pair has
    no sphere counterpart), ``step`` None outside the joint limits: then ask PyBullet.
    The pads and the layouts kept are the model's ``params`` (``MotionParams.sphere_*``).
    """

    def __init__(self, model):
        self.model = model
        self.params = getattr(model, "params", DEFAULT)
        self._pads = (self.params.sphere_bound_pad_m, self.params.sphere_coarse_m)  # bounded_step's pad, coarse
        self.exact = model.exact
        self._arguments = None
        self._out = np.zeros(3)
        self._layouts: dict = {}

    def _read_layout(self) -> None:
        """Which bounds make each target's distance (``self._keys``, ``self._starts``/``self._rows``).

        Each query's ``refresh()`` lays the model out again, mostly as before: a layout seen
        already is taken from ``self._layouts`` (reading one took ~2 ms a query)."""
        model, exact = self.model, self.exact
        self._arguments = model._arguments
        key = (tuple(model.groups), tuple(model.primitives.owner), model.threshold.tobytes(), tuple(model.pair_links),
               tuple(exact.self_pairs), exact._held_touch, None if exact.held is None else exact.held.body,
               tuple(exact.links), tuple(model.moving))
        layout = self._layouts.get(key)
        if layout is None:
            if len(self._layouts) >= self.params.sphere_layouts_kept:
                self._layouts.clear()
            self._lay_out()
            layout = self._layouts[key] = (self._keys, self._starts, self._rows, self._complete, self._owners,
                                           self._target_group, self._target_stop)
        (self._keys, self._starts, self._rows, self._complete, self._owners, self._target_group,
         self._target_stop) = layout
        self._scratch = np.zeros(max(1, len(self._rows)))
        count = len(self._keys)
        self._distances, self._nearest, self._rough = np.zeros(count), np.zeros(count, np.int64), np.zeros(count)
        self._speeds = np.zeros(count)

    def _lay_out(self) -> None:
        model, exact = self.model, self.exact
        groups, owners = model.groups, model.primitives.owner
        count = len(owners)
        targets: dict = {}
        for g, link in enumerate(groups):
            for k, owner in enumerate(owners):
                if model.threshold[g, k] <= kernel.NEVER:
                    continue
                if not isinstance(owner, tuple):  # an obstacle body
                    key = ("held", None) if link is None else ("links", link)
                else:
                    other = owner[1]
                    key = ("held_links", other) if link is None else ("pairs", tuple(sorted((link, other))))
                targets.setdefault(key, []).append(g * count + k)
        for s, (a, b, _) in enumerate(model.pair_links):
            key = ("held_links", b if a is None else a) if a is None or b is None else ("pairs", tuple(sorted((a, b))))
            targets.setdefault(key, []).append(-s - 1)
        self._keys = list(targets)
        self._starts = np.cumsum([0] + [len(rows) for rows in targets.values()]).astype(np.int64)
        self._rows = np.array([r for rows in targets.values() for r in rows], np.int64)
        speed_of = [self._speed_key(kind, key) for kind, key in self._keys]
        self._target_group = np.array([g for g, _ in speed_of], np.int64).reshape(len(self._keys))
        self._target_stop = np.array([stop for _, stop in speed_of], np.int64).reshape(len(self._keys))
        moving = set(model.moving)
        # a checked pair of moving links with no bound was left out because its distance
        # table never drops below 0 (``SphereChecker._build_self_pairs``): proven apart
        proven_apart = [pair for pair in exact.self_pairs if ("pairs", pair) not in targets]
        held_needed = [] if exact.held is None else [link for link in exact.links if link not in exact._held_touch]
        self._complete = (all(set(pair) <= moving for pair in proven_apart)
                          and all(("held_links", link) in targets for link in held_needed))
        self._owners = owners

    def _speed_key(self, kind: str, key) -> tuple[int, int]:
        """(group, stop frame) whose speed bounds target (kind, key) (``motion_speed.body_speeds``),
        or (-1, -1): a body is its group with every joint; a pair, the downstream body's
        group with the joints below the upstream body's frame (none when neither is upstream)."""
        model = self.model
        frame_of = model.chain.frame_of
        parent = model.chain.parent_frame
        if kind in ("links", "held"):
            return model.groups.index(key), -1
        a, b = key if kind == "pairs" else (key, None)  # the held object is downstream of every link
        held_link = None if model.exact.held is None else model.exact.held.link
        frame_a, frame_b = (frame_of[held_link] if link is None else frame_of[link] for link in (a, b))

        def above(upper: int, lower: int) -> bool:  # is frame ``upper`` on the chain from ``lower`` up?
            while lower >= 0:
                if lower == upper:
                    return True
                lower = parent[lower]
            return upper == -1

        for low, frame_low, frame_high in ((b, frame_b, frame_a), (a, frame_a, frame_b)):
            if low in model.groups and above(frame_high, frame_low):
                return model.groups.index(low), frame_high
        return -1, -1

    def targets(self) -> list[tuple] | None:
        """The targets of ``step`` (in its order), or None when the model gives no bounds."""
        if self.model.blocked:
            return None
        if self._arguments is not self.model._arguments:
            self._read_layout()
        return self._keys if self._complete else None

    def distances(self, q) -> dict | None:
        """{target: its finest lower bound at ``q``} (no PyBullet), or None (no bounds, or outside the limits)."""
        keys = self.targets()
        if keys is None:
            return None
        ones, zeros = np.ones(len(keys)), np.zeros(len(keys))
        if not bounded_step(np.asarray(q, float), *self.model._arguments, self._scratch, *self._pads, FAR,
                            self._starts, self._rows, ones, zeros, self._distances, self._out, self._nearest,
                            self._rough, np.zeros(len(self.model.joints)), self._target_group, self._target_stop, zeros,
                            self._speeds):
            return None
        return dict(zip(keys, self._distances.tolist()))

    def step(self, q, rates: np.ndarray, margins: np.ndarray, accels: np.ndarray, dq: np.ndarray, cap: float,
             eps: float, near: float):
        """(fraction of the edge ``dq`` proven free either side of ``q``, obstacles within ``eps``
        beyond their margin (the robot's id: itself), least distance) at ``q`` (one validity
        check), or None outside the joint limits. Targets whose bound leaves less than
        ``near`` slack are measured by PyBullet (capped at ``cap``), and the step and the
        stuck obstacles are theirs. ``rates``/``accels``: ``motion_speed.stretch``'s per target."""
        model = self.model
        model.stats.checks += 1
        distances = self._distances
        if not bounded_step(np.asarray(q, float), *model._arguments, self._scratch, *self._pads, near,
                            self._starts, self._rows, rates, margins, distances, self._out, self._nearest,
                            self._rough, dq, self._target_group, self._target_stop, accels, self._speeds):
            return None
        step, least, minimum = self._out
        if least >= near:
            return float(step), set(), float(minimum)
        slack = distances - margins
        close = np.flatnonzero((rates > 0) & (slack < near))
        self.exact.set_configuration(q)
        stuck: set = set()
        for t in close:
            distances[t], nearest = self._measured(int(t), cap)
            if distances[t] - margins[t] <= eps:
                stuck.add(nearest)
        step = least_stretch(distances, margins, rates, self._speeds, accels)
        return (step if step < FAR else np.inf), stuck, float(np.min(distances)) if len(distances) else np.inf

    def _measured(self, t: int, cap: float) -> tuple[float, object]:
        """PyBullet's distance of target ``t`` (capped at ``cap``; the robot at the step's
        configuration) and what is nearest: an obstacle id, or the robot's id for a pair."""
        exact, client, body = self.exact, self.exact.client, self.exact.body
        kind, key = self._keys[t]
        rows = self._rows[self._starts[t]:self._starts[t + 1]]
        rough = self._scratch[self._starts[t]:self._starts[t + 1]]
        if kind in ("pairs", "held_links"):
            a, b = (key if kind == "pairs" else (None, key))
            points = (p.getClosestPoints(body, body, cap, linkIndexA=a, linkIndexB=b, physicsClientId=client)
                      if a is not None else
                      p.getClosestPoints(exact.held.body, body, cap, linkIndexB=b, physicsClientId=client))
            return min([cap, *(point[8] for point in points)]), body
        owners = self._owners
        count = len(owners)
        distance, nearest, asked = np.inf, None, set()
        for row, bound in zip(rows, rough):
            owner = owners[row % count]
            if bound >= cap:
                if bound < distance:  # not measured: farther than the cap already
                    distance, nearest = bound, owner
                continue
            if owner in asked:
                continue
            asked.add(owner)
            points = (p.getClosestPoints(exact.held.body, owner, cap, physicsClientId=client) if kind == "held" else
                      p.getClosestPoints(body, owner, cap, linkIndexA=key, physicsClientId=client))
            measured = min([cap, *(point[8] for point in points)])
            if measured < distance:
                distance, nearest = measured, owner
        return distance, nearest


def sphere_bounds(model) -> SphereBounds:
    """The model's ``SphereBounds`` (made once per model)."""
    bounds = getattr(model, "_bounds", None)
    if bounds is None:
        bounds = model._bounds = SphereBounds(model)
    return bounds
