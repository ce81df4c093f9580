"""The sphere model's per-configuration test, compiled with numba: the planner's validity check.

One call does all the work of one configuration in machine code: forward kinematics of
the planned joints, each moving group's spheres against the primitives near the arm
(boxes and cylinders), the checked self-collision sphere pairs, and the exact distance
tables of the wrist pairs (a numpy version paid ~100 numpy calls of 4-9 us each).

Two levels, both conservative (an alarm may be false, a clearance never is):

1. spheres: a group's bounding sphere, then its spheres (which hold every point of the
   link's collision hull) against the primitive or the other group's spheres (a wrist
   pair: its distance table);
2. where they touch, the convex hull itself (its vertices and face planes, in the
   group's frame) by separating axes: the primitive's face normals and the hull's face
   normals (for two links: each one's face planes against the other's vertices); an
   axis that separates by the threshold plus ``pad`` (beyond PyBullet's own shape
   margins) proves the pair apart.

All arrays come packed in two buffers (``floats``, ``ints``; ``sphere_layout.pack``):
numba checks the type of every argument at each call (~0.4 us an array here), so one
call with 40 arrays would cost more than the test itself. ``SLOTS_F``/``SLOTS_I`` name the
arrays; the first ``4 * (len(SLOTS_F) + len(SLOTS_I))`` ints are their (offset, shape)
headers. Scratch arrays live in the buffers too: the hot path allocates nothing.
Results go to ``out`` (uint8): ``G * P`` obstacle alarms, then one per checked pair.
Compiled code (~30 s) is cached (``motion.spheres.numba_cache``).
"""

from __future__ import annotations

import math

from motion.spheres.numba_cache import compiled
from motion.spheres.table_lookup import table_value

NEVER = -1e9  # a threshold at or below this marks a pair that is never checked

SLOTS_F = ("from_joint", "axes", "local", "radius", "bound_centre", "bound_radius", "hull_vertices", "hull_planes",
           "prim_rotation", "prim_centre", "prim_half", "prim_radius", "threshold", "pair_threshold",
           "table_lower", "table_step", "table_values", "table_rate", "params", "limits", "frames", "centres", "bounds", "points",
           "work")
SLOTS_I = ("parent", "prismatic", "group_frame", "sphere_count", "hull_count", "plane_count", "prim_cylinder",
           "pair_a", "pair_b", "table_columns", "table_shape", "table_offset", "table_groups", "placed")
SCRATCH = ("frames", "centres", "bounds", "points", "work", "placed")
(FROM_JOINT, AXES, LOCAL, RADIUS, BOUND_CENTRE, BOUND_RADIUS, HULL_VERTICES, HULL_PLANES, PRIM_ROTATION, PRIM_CENTRE,
 PRIM_HALF, PRIM_RADIUS, THRESHOLD, PAIR_THRESHOLD, TABLE_LOWER, TABLE_STEP, TABLE_VALUES, TABLE_RATE, PARAMS, LIMITS, FRAMES,
 CENTRES, BOUNDS, POINTS, WORK) = range(len(SLOTS_F))
(PARENT, PRISMATIC, GROUP_FRAME, SPHERE_COUNT, HULL_COUNT, PLANE_COUNT, PRIM_CYLINDER, PAIR_A, PAIR_B, TABLE_COLUMNS,
 TABLE_SHAPE, TABLE_OFFSET, TABLE_GROUPS, PLACED) = range(len(SLOTS_F), len(SLOTS_F) + len(SLOTS_I))


@compiled
def slot_view(buffer, ints, slot):
    """The flat (1-D) view of a slot: slicing is free, numba's reshape is not (~0.25 us)."""
    h = 4 * slot
    return buffer[ints[h]:ints[h] + ints[h + 1] * ints[h + 2] * ints[h + 3]]


@compiled
def slot_width(ints, slot, axis):
    """The length of a slot's array along ``axis`` (from its header)."""
    return ints[4 * slot + 1 + axis]


@compiled
def forward_kinematics(q, parent_frame, from_joint, axes, prismatic, frames, work):
    """World poses of the planned joints' child frames at ``q``, flat (F, 3, 4) into ``frames``:
    frame[k] = frame[parent(k)] @ parent_from_joint[k] @ motion_k(q_k) (Rodrigues or a shift)."""
    motion, local = work[0:12], work[12:24]
    for k in range(q.shape[0]):
        ax, ay, az = axes[3 * k], axes[3 * k + 1], axes[3 * k + 2]
        motion[:] = 0.0
        if prismatic[k]:
            motion[0] = motion[5] = motion[10] = 1.0
            motion[3], motion[7], motion[11] = q[k] * ax, q[k] * ay, q[k] * az
        else:
            s, c = math.sin(q[k]), math.cos(q[k])
            v = 1.0 - c
            motion[0], motion[1], motion[2] = c + v * ax * ax, v * ax * ay - s * az, v * ax * az + s * ay
            motion[4], motion[5], motion[6] = v * ax * ay + s * az, c + v * ay * ay, v * ay * az - s * ax
            motion[8], motion[9], motion[10] = v * ax * az - s * ay, v * ay * az + s * ax, c + v * az * az
        _compose(from_joint[12 * k:12 * k + 12], motion, local)
        parent = parent_frame[k]
        if parent < 0:
            frames[12 * k:12 * k + 12] = local
        else:
            _compose(frames[12 * parent:12 * parent + 12], local, frames[12 * k:12 * k + 12])


@compiled
def _compose(a, b, out):
    """out = a @ b for 3x4 rigid transforms stored flat (row-major)."""
    for i in range(3):
        for j in range(4):
            acc = a[4 * i + 3] if j == 3 else 0.0
            for m in range(3):
                acc += a[4 * i + m] * b[4 * m + j]
            out[4 * i + j] = acc


@compiled
def _apply(frame, x, y, z, out):
    for i in range(3):
        out[i] = frame[4 * i] * x + frame[4 * i + 1] * y + frame[4 * i + 2] * z + frame[4 * i + 3]


@compiled
def signed_distance(px, py, pz, rotation, centre, half, cylinder):
    """Signed distance from a point to a box (or a cylinder along its local z); < 0 inside.
    ``rotation``: world_from_primitive, flat 3x3 (row-major)."""
    dx, dy, dz = px - centre[0], py - centre[1], pz - centre[2]
    lx = dx * rotation[0] + dy * rotation[3] + dz * rotation[6]
    ly = dx * rotation[1] + dy * rotation[4] + dz * rotation[7]
    lz = dx * rotation[2] + dy * rotation[5] + dz * rotation[8]
    if cylinder:
        q0, q1 = math.sqrt(lx * lx + ly * ly) - half[0], -1e9
    else:
        q0, q1 = abs(lx) - half[0], abs(ly) - half[1]
    q2 = abs(lz) - half[2]
    outside = math.sqrt(max(q0, 0.0) ** 2 + max(q1, 0.0) ** 2 + max(q2, 0.0) ** 2)
    return outside + min(max(q0, max(q1, q2)), 0.0)


@compiled
def _relative(rotation, origin, frame, mat, off):
    """mat (flat 3x3), off: x_into = mat @ x_frame + off, into the frame of axes ``rotation``
    (flat 3x3, columns the axes, row stride ``4`` when it is a 3x4 frame) at ``origin``."""
    stride = 4 if rotation.shape[0] == 12 else 3
    for i in range(3):
        off[i] = 0.0
        for j in range(3):
            acc = 0.0
            for m in range(3):
                acc += rotation[stride * m + i] * frame[4 * m + j]
            mat[3 * i + j] = acc
            off[i] += rotation[stride * j + i] * (frame[4 * j + 3] - origin[j])


@compiled
def hull_gap_to_primitive(frame, vertices, count, planes, plane_count, rotation, centre, half, cylinder, floor, stop,
                          work) -> float:
    """The widest gap (a lower bound of their distance) a separating axis shows between the hull
    (at ``frame``) and the primitive: its face normals (a cylinder's x/y extent is its radius),
    the hull's. Gaps above ``floor`` only (else -1e9); returns once one reaches ``stop``."""
    mat, off = work[24:33], work[33:36]
    _relative(rotation, centre, frame, mat, off)
    best = -1e9
    for i in range(3):
        lo, hi = 1e9, -1e9
        for v in range(count):
            w = mat[3 * i] * vertices[3 * v] + mat[3 * i + 1] * vertices[3 * v + 1] + mat[3 * i + 2] * vertices[3 * v + 2]
            lo, hi = min(lo, w + off[i]), max(hi, w + off[i])
        gap = max(lo - half[i], -half[i] - hi)
        best = gap if gap >= floor and gap > best else best
        if best >= stop:
            return best
    for h in range(plane_count):  # the hull's face normals, in the primitive's frame
        nx, ny, nz = planes[4 * h], planes[4 * h + 1], planes[4 * h + 2]
        px = mat[0] * nx + mat[1] * ny + mat[2] * nz
        py = mat[3] * nx + mat[4] * ny + mat[5] * nz
        pz = mat[6] * nx + mat[7] * ny + mat[8] * nz
        if cylinder:
            support = abs(pz) * half[2] + math.sqrt(px * px + py * py) * half[0]
        else:
            support = abs(px) * half[0] + abs(py) * half[1] + abs(pz) * half[2]
        gap = planes[4 * h + 3] - support - (px * off[0] + py * off[1] + pz * off[2])
        best = gap if gap >= floor and gap > best else best
        if best >= stop:
            return best
    return best


@compiled
def planes_gap(frame_a, planes_a, plane_count_a, frame_b, vertices_b, count_b, floor, stop, points, work) -> float:
    """The widest gap (a lower bound of the hulls' distance) between a face plane of hull A (at
    ``frame_a``) and all of B's vertices. Above ``floor`` only (else -1e9); returns at ``stop``."""
    mat, off = work[24:33], work[33:36]
    _relative(frame_a, frame_a[3::4], frame_b, mat, off)
    for v in range(count_b):
        x, y, z = vertices_b[3 * v], vertices_b[3 * v + 1], vertices_b[3 * v + 2]
        for i in range(3):
            points[3 * v + i] = mat[3 * i] * x + mat[3 * i + 1] * y + mat[3 * i + 2] * z + off[i]
    witness = 0  # the last vertex found nearest a plane: when the hulls meet, it is inside most
    best = -1e9
    for h in range(plane_count_a):
        nx, ny, nz, d = planes_a[4 * h], planes_a[4 * h + 1], planes_a[4 * h + 2], planes_a[4 * h + 3]
        needed = max(floor, best)
        if nx * points[3 * witness] + ny * points[3 * witness + 1] + nz * points[3 * witness + 2] + d < needed:
            continue
        gap = 1e9
        for v in range(count_b):
            value = nx * points[3 * v] + ny * points[3 * v + 1] + nz * points[3 * v + 2] + d
            if value < gap:
                gap = value
                if gap < needed:
                    witness = v
                    break
        if gap >= needed:
            best = gap
            if best >= stop:
                return best
    return best


@compiled
def hulls_gap(floats, ints, a, b, floor, stop) -> float:
    """``planes_gap`` both ways between two groups' hulls: the wider gap (a lower bound of their distance)."""
    frames, group_frame = slot_view(floats, ints, FRAMES), slot_view(ints, ints, GROUP_FRAME)
    vertices, planes = slot_view(floats, ints, HULL_VERTICES), slot_view(floats, ints, HULL_PLANES)
    counts, plane_counts = slot_view(ints, ints, HULL_COUNT), slot_view(ints, ints, PLANE_COUNT)
    points, work = slot_view(floats, ints, POINTS), slot_view(floats, ints, WORK)
    vw, hw = 3 * slot_width(ints, HULL_VERTICES, 1), 4 * slot_width(ints, HULL_PLANES, 1)
    fa, fb = frames[12 * group_frame[a]:12 * group_frame[a] + 12], frames[12 * group_frame[b]:12 * group_frame[b] + 12]
    gap = planes_gap(fa, planes[hw * a:hw * (a + 1)], plane_counts[a], fb, vertices[vw * b:vw * (b + 1)], counts[b],
                     floor, stop, points, work)
    if gap >= stop:
        return gap
    return max(gap, planes_gap(fb, planes[hw * b:hw * (b + 1)], plane_counts[b], fa, vertices[vw * a:vw * (a + 1)],
                               counts[a], max(floor, gap), stop, points, work))


@compiled
def _obstacle_alarms(floats, ints, out, stop) -> int:
    frames, group_frame = slot_view(floats, ints, FRAMES), slot_view(ints, ints, GROUP_FRAME)
    radius, counts = slot_view(floats, ints, RADIUS), slot_view(ints, ints, SPHERE_COUNT)
    bounds, bound_radius = slot_view(floats, ints, BOUNDS), slot_view(floats, ints, BOUND_RADIUS)
    vertices, planes = slot_view(floats, ints, HULL_VERTICES), slot_view(floats, ints, HULL_PLANES)
    hull_count, plane_count = slot_view(ints, ints, HULL_COUNT), slot_view(ints, ints, PLANE_COUNT)
    rotation, centre = slot_view(floats, ints, PRIM_ROTATION), slot_view(floats, ints, PRIM_CENTRE)
    half, prim_radius = slot_view(floats, ints, PRIM_HALF), slot_view(floats, ints, PRIM_RADIUS)
    cylinder, threshold = slot_view(ints, ints, PRIM_CYLINDER), slot_view(floats, ints, THRESHOLD)
    centres, work = slot_view(floats, ints, CENTRES), slot_view(floats, ints, WORK)
    pad = slot_view(floats, ints, PARAMS)[0]
    kw, vw, hw = slot_width(ints, LOCAL, 1), 3 * slot_width(ints, HULL_VERTICES, 1), 4 * slot_width(ints, HULL_PLANES, 1)
    groups, primitives = group_frame.shape[0], prim_radius.shape[0]
    alarms = 0
    for g in range(groups):
        bx, by, bz = bounds[3 * g], bounds[3 * g + 1], bounds[3 * g + 2]
        frame = frames[12 * group_frame[g]:12 * group_frame[g] + 12]
        for k in range(primitives):
            limit = threshold[g * primitives + k]
            if limit <= NEVER:
                continue
            dx, dy, dz = bx - centre[3 * k], by - centre[3 * k + 1], bz - centre[3 * k + 2]
            reach = bound_radius[g] + prim_radius[k] + limit
            if reach <= 0.0 or dx * dx + dy * dy + dz * dz >= reach * reach:
                continue
            rot, cen, hal, cyl = rotation[9 * k:9 * k + 9], centre[3 * k:3 * k + 3], half[3 * k:3 * k + 3], cylinder[k] != 0
            if signed_distance(bx, by, bz, rot, cen, hal, cyl) - bound_radius[g] >= limit:
                continue
            place(floats, ints, g)
            touching = False
            for s in range(counts[g]):
                o = 3 * (g * kw + s)
                if signed_distance(centres[o], centres[o + 1], centres[o + 2], rot, cen, hal, cyl) - radius[g * kw + s] < limit:
                    touching = True
                    break
            if touching and hull_gap_to_primitive(frame, vertices[vw * g:vw * (g + 1)], hull_count[g],
                                                  planes[hw * g:hw * (g + 1)], plane_count[g], rot, cen, hal, cyl,
                                                  limit + pad, limit + pad, work) < limit + pad:
                out[g * primitives + k] = 1
                alarms += 1
                if stop:
                    return alarms
    return alarms


@compiled
def place(floats, ints, g):
    """World centres of group g's spheres, once per configuration."""
    placed = slot_view(ints, ints, PLACED)
    if placed[g]:
        return
    frames, group_frame = slot_view(floats, ints, FRAMES), slot_view(ints, ints, GROUP_FRAME)
    local, centres, counts = slot_view(floats, ints, LOCAL), slot_view(floats, ints, CENTRES), slot_view(ints, ints, SPHERE_COUNT)
    kw = slot_width(ints, LOCAL, 1)
    frame = frames[12 * group_frame[g]:12 * group_frame[g] + 12]
    for s in range(counts[g]):
        o = 3 * (g * kw + s)
        _apply(frame, local[o], local[o + 1], local[o + 2], centres[o:o + 3])
    placed[g] = 1


@compiled
def _spheres_touch(floats, ints, a, b, limit) -> bool:
    radius, counts = slot_view(floats, ints, RADIUS), slot_view(ints, ints, SPHERE_COUNT)
    bounds, bound_radius, centres = slot_view(floats, ints, BOUNDS), slot_view(floats, ints, BOUND_RADIUS), slot_view(floats, ints, CENTRES)
    kw = slot_width(ints, LOCAL, 1)
    place(floats, ints, a)
    place(floats, ints, b)
    for i in range(counts[a]):  # sphere i of a against b's bound, then against b's spheres
        oa = 3 * (a * kw + i)
        reach = radius[a * kw + i] + bound_radius[b] + limit
        ex, ey, ez = centres[oa] - bounds[3 * b], centres[oa + 1] - bounds[3 * b + 1], centres[oa + 2] - bounds[3 * b + 2]
        if reach <= 0.0 or ex * ex + ey * ey + ez * ez >= reach * reach:
            continue
        for j in range(counts[b]):
            ob = 3 * (b * kw + j)
            reach = radius[a * kw + i] + radius[b * kw + j] + limit
            ex, ey, ez = centres[oa] - centres[ob], centres[oa + 1] - centres[ob + 1], centres[oa + 2] - centres[ob + 2]
            if reach > 0.0 and ex * ex + ey * ey + ez * ez < reach * reach:
                return True
    return False


@compiled
def _pair_alarms(floats, ints, q, out, start, stop) -> int:
    bounds, bound_radius = slot_view(floats, ints, BOUNDS), slot_view(floats, ints, BOUND_RADIUS)
    pair_a, pair_b, pair_threshold = slot_view(ints, ints, PAIR_A), slot_view(ints, ints, PAIR_B), slot_view(floats, ints, PAIR_THRESHOLD)
    pad = slot_view(floats, ints, PARAMS)[0]
    alarms = 0
    for s in range(pair_a.shape[0]):
        a, b, limit = pair_a[s], pair_b[s], pair_threshold[s]
        dx, dy, dz = bounds[3 * a] - bounds[3 * b], bounds[3 * a + 1] - bounds[3 * b + 1], bounds[3 * a + 2] - bounds[3 * b + 2]
        reach = bound_radius[a] + bound_radius[b] + limit
        if reach <= 0.0 or dx * dx + dy * dy + dz * dz >= reach * reach:
            continue
        if _spheres_touch(floats, ints, a, b, limit) and hulls_gap(floats, ints, a, b, limit + pad, limit + pad) < limit + pad:
            out[start + s] = 1
            alarms += 1
            if stop:
                return alarms
    return alarms + _table_alarms(floats, ints, q, out, start + pair_a.shape[0], stop)


@compiled
def _table_alarms(floats, ints, q, out, start, stop) -> int:
    """Exact distance tables (lower bounds on a joint grid); a negative cell is tried with the hulls."""
    columns, shape = slot_view(ints, ints, TABLE_COLUMNS), slot_view(ints, ints, TABLE_SHAPE)
    offset, values = slot_view(ints, ints, TABLE_OFFSET), slot_view(floats, ints, TABLE_VALUES)
    lower, step, rate = slot_view(floats, ints, TABLE_LOWER), slot_view(floats, ints, TABLE_STEP), slot_view(floats, ints, TABLE_RATE)
    groups = slot_view(ints, ints, TABLE_GROUPS)  # the pair's two groups
    pad = slot_view(floats, ints, PARAMS)[0]
    alarms = 0
    for t in range(offset.shape[0]):
        hit = (table_value(q, t, columns, shape, offset, values, lower, step, rate) < 0.0
               and hulls_gap(floats, ints, groups[2 * t], groups[2 * t + 1], pad, pad) < pad)
        if hit:
            out[start + t] = 1
            alarms += 1
            if stop:
                return alarms
    return alarms


@compiled
def prepare(q, floats, ints) -> bool:
    """Forward kinematics at ``q`` and each group's bounding-sphere centre; no sphere placed
    yet (``_place`` does it on demand). False when ``q`` is outside the joint limits."""
    limits = slot_view(floats, ints, LIMITS)  # (2, F): lower, then upper
    joints = q.shape[0]
    for k in range(joints):
        if q[k] < limits[k] - 1e-9 or q[k] > limits[joints + k] + 1e-9:
            return False
    frames, work = slot_view(floats, ints, FRAMES), slot_view(floats, ints, WORK)
    forward_kinematics(q, slot_view(ints, ints, PARENT), slot_view(floats, ints, FROM_JOINT), slot_view(floats, ints, AXES),
                       slot_view(ints, ints, PRISMATIC), frames, work)
    group_frame, centre = slot_view(ints, ints, GROUP_FRAME), slot_view(floats, ints, BOUND_CENTRE)
    bounds, placed = slot_view(floats, ints, BOUNDS), slot_view(ints, ints, PLACED)
    for g in range(group_frame.shape[0]):
        placed[g] = 0
        f = 12 * group_frame[g]
        _apply(frames[f:f + 12], centre[3 * g], centre[3 * g + 1], centre[3 * g + 2], bounds[3 * g:3 * g + 3])
    return True


@compiled
def check_configuration(q, floats, ints, out, stop) -> int:
    """The sphere test of one configuration ``q``; returns the number of alarms (0: free), or
    -1 when ``q`` is outside the joint limits (the distance tables, and the pairs they prove
    apart, hold only within them). ``stop``: return at the first alarm (the rest of ``out`` stays 0)."""
    out[:] = 0
    if not prepare(q, floats, ints):
        return -1
    start = slot_view(ints, ints, GROUP_FRAME).shape[0] * slot_view(floats, ints, PRIM_RADIUS).shape[0]
    alarms = _obstacle_alarms(floats, ints, out, stop)
    if stop and alarms:
        return alarms
    return alarms + _pair_alarms(floats, ints, q, out, start, stop)
