"""The sphere collision model: a conservative, vectorised filter in front of the exact checker.

``SphereChecker`` wraps a ``CollisionChecker`` (the same robot, planned joints, obstacles,
held object, margins and self-collision pairs) and answers ``is_valid(q)`` from spheres:
the robot's links as stored sphere sets (``planners.motion.spheres_build``; every point of
a link's collision geometry lies inside its spheres), the held object as the cells of its
bounding boxes, the static bodies as boxes and cylinders (``planners.motion.primitives``),
forward kinematics in numpy (``planners.motion.kinematics``). Because the spheres contain
the robot, "free" from the spheres is free for PyBullet too; "colliding" may be a false
alarm (the spheres bulge out of the links by millimetres to centimetres), so such a
configuration is asked of the exact checker. ``is_valid`` therefore gives the exact
checker's answers, faster where the robot is clear of everything.

What stays exact: links no planned joint moves (the mobile base, ``panda_link0``) are
checked against the obstacles once per ``refresh()`` with PyBullet, and their boxes are
kept exactly as self-collision primitives; certification and execution monitoring use the
exact checker (``planners.motion.certify``).

Counting: every configuration is one check in the exact checker's ``stats`` (shared),
whichever model answers it, so a query counts the same checks as with the exact checker.
"""

from __future__ import annotations

import time
from typing import Sequence

import numpy as np
import pybullet as p

from planners.motion.collision import CollisionChecker
from planners.motion.kinematics import JointChain
from planners.motion.collision import _box, _overlap
from planners.motion.primitives import Primitives, body_primitives, shape_primitive, signed_distance
from planners.motion.certify import motion_bounds
from planners.motion.pair_tables import pair_table, stack_tables
from planners.motion.spheres_build import link_name, robot_name, spheres_for

NEVER = -1e9  # threshold of a pair that is never checked
HELD_CELLS = 3  # the held object's box is cut into cells of at most 1/3 of its largest extent


def _transform(matrix: np.ndarray, points: np.ndarray) -> np.ndarray:
    return points @ matrix[:3, :3].T + matrix[:3, 3]


def box_cells(half: np.ndarray, cells: int = HELD_CELLS) -> np.ndarray:
    """Spheres (k, 4) circumscribing the cells of a box of half extents ``half`` (its centre at 0)."""
    size = float(np.max(2 * half)) / cells
    counts = np.maximum(1, np.ceil(2 * half / size).astype(int))
    step = 2 * half / counts
    axes = [-half[i] + step[i] * (np.arange(counts[i]) + 0.5) for i in range(3)]
    centres = np.array(np.meshgrid(*axes, indexing="ij")).reshape(3, -1).T
    return np.column_stack([centres, np.full(len(centres), float(np.linalg.norm(step / 2)))])


def _joint_limits(client: int, body: int, joints) -> tuple[np.ndarray, np.ndarray]:
    infos = [p.getJointInfo(body, j, physicsClientId=client) for j in joints]
    return np.array([i[8] for i in infos], float), np.array([i[9] for i in infos], float)


class SphereChecker:
    """Validity of configurations from spheres, exact where the spheres are not sure.

    ``exact``: the ``CollisionChecker`` this model stands in front of (it supplies the
    robot, joints, obstacles, held object, margins, self pairs and the shared check count).
    ``data``: sphere data (``spheres_for``); default: the stored data of the robot's URDF.
    """

    def __init__(self, exact: CollisionChecker, *, data: dict | None = None):
        self.exact = exact
        self.client, self.body, self.joints = exact.client, exact.body, exact.joints
        self.stats = exact.stats  # one count for both models: budgets see every check
        self.fallbacks = 0  # configurations the spheres could not clear (asked of PyBullet)
        self.sphere_seconds = 0.0
        self.data = data if data is not None else spheres_for(self.client, self.body)
        self.limits = _joint_limits(self.client, self.body, self.joints)
        self._pose_key = None
        self.refresh()

    # ------------------------------------------------------------ set-up
    def _link_spheres(self, link: int) -> np.ndarray:
        entry = self.data["links"][link_name(self.client, self.body, link)]
        spheres = np.asarray(entry["spheres"], float)
        frame_from_link = self.chain.frame_from_link[link]
        return np.column_stack([_transform(frame_from_link, spheres[:, :3]), spheres[:, 3]])

    def _held_spheres(self) -> np.ndarray:
        """The held object's shapes as cell spheres, in the frame of the link holding it."""
        held = self.exact.held
        link_from_object = held.link_from_object.matrix()
        frame_from_object = self.chain.frame_from_link[held.link] @ link_from_object
        rows = []
        object_pose = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))  # shapes in the object's (base inertial) frame
        for shape in p.getCollisionShapeData(held.body, -1, physicsClientId=self.client):
            rotation, centre, half, _ = shape_primitive(shape, object_pose)
            cells = box_cells(half)
            object_points = cells[:, :3] @ rotation.T + centre
            rows.append(np.column_stack([_transform(frame_from_object, object_points), cells[:, 3]]))
        return np.vstack(rows)

    def _build_groups(self) -> None:
        """One group per moving link (and the held object): spheres padded to a common count."""
        self.groups: list = list(self.moving)
        sets = [self._link_spheres(link) for link in self.moving]
        frames = [self.chain.frame_of[link] for link in self.moving]
        if self.exact.held is not None:
            self.groups.append(None)  # the held object
            sets.append(self._held_spheres())
            frames.append(self.chain.frame_of[self.exact.held.link])
        width = max(len(s) for s in sets)
        self.local = np.zeros((len(sets), width, 3))
        self.radius = np.full((len(sets), width), NEVER)  # padding: a sphere that reaches nothing
        self.bound_centre = np.zeros((len(sets), 3))
        self.bound_radius = np.zeros(len(sets))
        for g, spheres in enumerate(sets):
            self.local[g, : len(spheres)] = spheres[:, :3]
            self.local[g, len(spheres):] = spheres[0, :3]
            self.radius[g, : len(spheres)] = spheres[:, 3]
            centre = (spheres[:, :3].min(axis=0) + spheres[:, :3].max(axis=0)) / 2
            self.bound_centre[g] = centre
            self.bound_radius[g] = float(np.max(np.linalg.norm(spheres[:, :3] - centre, axis=1) + spheres[:, 3]))
        self.group_frame = np.array(frames, int)

    def _build_self_pairs(self) -> None:
        """Robot-robot and held-robot pairs the exact checker checks, as sphere pairs, or (a
        pair that only one or two planned joints move apart) as an exact distance table."""
        exact = self.exact
        checked = {tuple(sorted(pair)) for pair in exact.self_pairs}
        touch = exact._held_touch
        spheres, tables = [], []
        for a in range(len(self.groups)):
            for b in range(a + 1, len(self.groups)):
                la, lb = self.groups[a], self.groups[b]
                if la is None or lb is None:
                    link = lb if la is None else la
                    if link not in touch:
                        spheres.append((a, b, exact.margin))
                elif tuple(sorted((la, lb))) in checked:
                    table = self._table(la, lb)
                    if table is None:
                        spheres.append((a, b, 0.0))
                    elif np.min(table.bound) < 0.0:  # a table that never drops below 0 proves the pair apart
                        tables.append((la, lb, table))
        self.pair_a = np.array([a for a, _, _ in spheres], int)
        self.pair_b = np.array([b for _, b, _ in spheres], int)
        self.pair_threshold = np.array([t for _, _, t in spheres], float)
        self.tables = tables
        self._stacked = stack_tables([table for _, _, table in tables]) if tables else []
        self.pair_links = [(self.groups[a], self.groups[b], t) for a, b, t in spheres]
        self.pair_links += [(la, lb, 0.0) for la, lb, _ in tables]

    def _table(self, link_a: int, link_b: int):
        """The distance table of a pair moved apart by at most two planned joints (else None)."""
        bounds = motion_bounds(self.exact)
        if link_a not in bounds.keys or link_b not in bounds.keys:
            return None
        i, j = bounds.row(link_a), bounds.row(link_b)
        columns = list(np.flatnonzero(bounds.moved[i] ^ bounds.moved[j]))
        if not 1 <= len(columns) <= 2 or any(self.limits[1][c] <= self.limits[0][c] for c in columns):
            return None
        rates = bounds.pair_radius(link_a, link_b)
        key = (robot_name(self.client, self.body), link_a, link_b, tuple(self.joints), self._joint_key)
        with self.exact.preserved_state():
            return pair_table(self.exact, key, link_a, link_b, columns, rates, *self.limits, self.exact.configuration())

    def _unplanned_state(self) -> tuple:
        """The base pose and the joints not planned (fingers, head): the chain's constants."""
        others = [j for j in range(p.getNumJoints(self.body, physicsClientId=self.client)) if j not in self.joints]
        states = p.getJointStates(self.body, others, physicsClientId=self.client) if others else []
        base = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        self._joint_key = tuple(round(s[0], 9) for s in states)
        return self._joint_key + tuple(round(v, 9) for v in (*base[0], *base[1]))

    def _build_chain(self) -> None:
        with self.exact.preserved_state():
            self.chain = JointChain(self.client, self.body, self.joints)
        self.moving = [link for link in self.exact.links if self.chain.frame_of[link] != -1]
        self.fixed = [link for link in self.exact.links if self.chain.frame_of[link] == -1]
        self._build_groups()
        self._build_self_pairs()

    def refresh(self) -> None:
        """Re-read the obstacles (as primitives) and the exact status of the unmoving links;
        the kinematic chain again when the base or an unplanned joint moved."""
        exact = self.exact
        exact.refresh()
        key = self._unplanned_state()
        if key != self._pose_key:
            self._build_chain()
            self._pose_key = key
        obstacles = Primitives.empty()
        for body in exact.obstacles:
            obstacles = obstacles.concat(body_primitives(self.client, body))
        own = Primitives.empty()
        for link in self.fixed:
            own = own.concat(body_primitives(self.client, self.body, [link], owner=("link", link)))
        obstacles = obstacles.subset(self._within_reach(obstacles))
        self.primitives = obstacles.concat(own)
        self._reach_sum = self.bound_radius[:, None] + self.primitives.radius()[None, :]
        checked = {tuple(sorted(pair)) for pair in exact.self_pairs}
        threshold = np.full((len(self.groups), len(self.primitives)), NEVER)
        for g, link in enumerate(self.groups):
            threshold[g, : len(obstacles)] = exact.held_margin if link is None else exact.margin
            for k, owner in enumerate(own.owner):
                other = owner[1]
                if link is None:
                    ok = other not in exact._held_touch
                    threshold[g, len(obstacles) + k] = exact.margin if ok else NEVER
                elif tuple(sorted((link, other))) in checked:
                    threshold[g, len(obstacles) + k] = 0.0
        self.threshold = threshold
        self.blocked = self._fixed_links_blocked()

    def _within_reach(self, prims: Primitives) -> np.ndarray:
        """(P,) bool: primitives the moving links (and held object) can come near. With only
        revolute joints planned, every moving point stays within the sum of the frame
        offsets (plus a group's bound) of the first planned joint's origin; else keep all."""
        chain = self.chain
        if chain.prismatic.any() or not len(prims) or np.any(chain.parent_frame[1:] == -1):
            return np.ones(len(prims), bool)
        origin = chain.poses(np.zeros((1, len(self.joints))))[0, 0, :3, 3]  # on joint 1's axis at any q
        offsets = float(np.linalg.norm(chain.parent_from_joint[1:, :3, 3], axis=1).sum())
        reach = offsets + float(np.max(np.linalg.norm(self.bound_centre, axis=1) + self.bound_radius))
        margin = max(self.exact.margin, self.exact.held_margin)
        distance = signed_distance(origin, prims.rotation, prims.centre, prims.half, prims.cylinder)
        return distance < reach + margin

    def _fixed_links_blocked(self) -> bool:
        """Do the links no planned joint moves touch an obstacle (then every q collides)?"""
        margin = self.exact.margin
        for link in self.fixed:
            box = _box(*p.getAABB(self.body, link, physicsClientId=self.client), margin)
            for obstacle, obstacle_box in self.exact._obstacle_boxes.items():
                if _overlap(box, obstacle_box) and p.getClosestPoints(
                        self.body, obstacle, margin, linkIndexA=link, physicsClientId=self.client):
                    return True
        return False

    # ------------------------------------------------------------ checks
    def sphere_centres(self, q) -> tuple[np.ndarray, np.ndarray]:
        """World centres (N, G, K, 3) of every group's spheres and (N, G, 3) of their bounds."""
        frames = self.chain.poses(q)[:, self.group_frame]  # (N, G, 4, 4)
        rotation, translation = frames[..., :3, :3], frames[..., :3, 3]
        transposed = rotation.swapaxes(-1, -2)
        centres = self.local @ transposed + translation[:, :, None, :]  # G small matmuls, not G*K
        bounds = (self.bound_centre[:, None, :] @ transposed)[:, :, 0, :] + translation
        return centres, bounds

    def alarms(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Sphere alarms at configurations ``q`` (N, F): (N,) bool "may touch an obstacle" and
        (N, pairs) bool "this robot-robot (or held-robot) pair may touch". No alarm is a proof
        of freedom; an alarm may be false (the spheres are larger than the links)."""
        q = np.atleast_2d(np.asarray(q, float))
        obstacle = np.full(len(q), bool(self.blocked))
        pairs = np.zeros((len(q), len(self.pair_links)), bool)
        for positions, stacked in self._stacked:
            pairs[:, len(self.pair_a) + np.asarray(positions)] = stacked.lower_bounds(q) < 0.0
        centres, bounds = self.sphere_centres(q)
        prims = self.primitives
        if len(prims) and not self.blocked:
            # 1: link bounds against the primitives' bounding spheres; 2: against the primitives
            gap = np.linalg.norm(bounds[:, :, None, :] - prims.centre, axis=3) - self._reach_sum
            n, g, k = np.nonzero(gap < self.threshold)
            if len(n):
                near = signed_distance(bounds[n, g], prims.rotation[k], prims.centre[k], prims.half[k], prims.cylinder[k])
                close = near - self.bound_radius[g] < self.threshold[g, k]
                n, g, k = n[close], g[close], k[close]
            if len(n):
                d = signed_distance(centres[n, g], prims.rotation[k][:, None], prims.centre[k][:, None],
                                    prims.half[k][:, None], prims.cylinder[k][:, None])
                touching = (d - self.radius[g] < self.threshold[g, k][:, None]).any(axis=1)
                obstacle[n[touching]] = True
        if len(self.pair_a):
            a, b = self.pair_a, self.pair_b
            gap = np.linalg.norm(bounds[:, a] - bounds[:, b], axis=2) - self.bound_radius[a] - self.bound_radius[b]
            n, k = np.nonzero(gap < self.pair_threshold)
            if len(n):
                ga, gb = a[k], b[k]
                d = np.linalg.norm(centres[n, ga][:, :, None, :] - centres[n, gb][:, None, :, :], axis=3)
                d = d - self.radius[ga][:, :, None] - self.radius[gb][:, None, :]
                touching = (d < self.pair_threshold[k][:, None, None]).any(axis=(1, 2))
                pairs[n[touching], k[touching]] = True
        return obstacle, pairs

    def spheres_collide(self, q) -> np.ndarray:
        """(N,) bool: any sphere alarm at configurations ``q`` (False proves the configuration free)."""
        obstacle, pairs = self.alarms(q)
        return obstacle | pairs.any(axis=1)

    def is_valid(self, q: Sequence[float]) -> bool:
        """The exact checker's answer at ``q``: from the spheres when they clear it; else from
        PyBullet, for the whole robot (an obstacle alarm) or for the alarmed pairs only."""
        self.stats.checks += 1
        began = time.perf_counter()
        obstacle, pairs = self.alarms(q)
        self.sphere_seconds += time.perf_counter() - began
        return self._settle(q, obstacle[0], pairs[0])

    def states_valid(self, configurations: np.ndarray, budget=None) -> bool:
        """Are all ``configurations`` (N, F) valid (the exact checker's answers)? One vectorised
        sphere test for all, then a walk in the given order that asks PyBullet where the
        spheres raised an alarm and stops at the first invalid one. Each state walked is one
        check and passes ``budget`` (a ``CheckBudget``) like a single check would."""
        configurations = np.atleast_2d(np.asarray(configurations, float))
        began = time.perf_counter()
        obstacle, pairs = self.alarms(configurations)
        alarm = obstacle | pairs.any(axis=1)
        self.sphere_seconds += time.perf_counter() - began
        for row, q in enumerate(configurations):
            if budget is None:
                self.stats.checks += 1
                valid = not alarm[row] or self._settle(q, obstacle[row], pairs[row])
            else:
                valid = budget.check(lambda: self._count(not alarm[row] or self._settle(q, obstacle[row], pairs[row])))
            if not valid:
                return False
        return True

    def _count(self, valid: bool) -> bool:
        self.stats.checks += 1
        return valid

    def _settle(self, q, obstacle_alarm: bool, pair_alarms: np.ndarray) -> bool:
        """PyBullet's answer where the spheres raised an alarm (no alarm: free)."""
        if obstacle_alarm:
            self.fallbacks += 1
            self.stats.checks -= 1  # the exact checker counts this configuration itself
            return self.exact.is_valid(q)
        alarmed = np.flatnonzero(pair_alarms)
        if not len(alarmed):
            return True
        self.fallbacks += 1
        self.exact.set_configuration(q)
        return not any(self._pair_touching(k) for k in alarmed)

    def _pair_touching(self, k: int) -> bool:
        """PyBullet's answer for one checked pair at the current configuration (the exact checker's distances)."""
        a, b, distance = self.pair_links[k]
        if a is None or b is None:
            link = b if a is None else a
            points = p.getClosestPoints(self.exact.held.body, self.body, distance, linkIndexB=link,
                                        physicsClientId=self.client)
        else:
            points = p.getClosestPoints(self.body, self.body, distance, linkIndexA=a, linkIndexB=b,
                                        physicsClientId=self.client)
        return bool(points)

    @property
    def checks(self) -> int:
        return self.stats.checks
