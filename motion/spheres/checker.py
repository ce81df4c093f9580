"""The sphere collision model: a conservative, compiled filter in front of the exact checker.

``SphereChecker`` wraps a ``CollisionChecker`` (the same robot, planned joints, obstacles,
held object, margins and self-collision pairs) and answers ``is_valid(q)`` from spheres:
the robot's links as stored sphere sets (``motion.spheres.build``; every point of
a link's collision geometry lies inside its spheres), the held object as the cells of its
bounding boxes, the static bodies as boxes and cylinders (``motion.spheres.primitives``).
One compiled call per configuration (``motion.spheres.kernel``) does the forward
kinematics and the tests; where spheres touch, the link's convex hull is tried against
the primitive (or the other link's hull) with separating axes before an alarm is raised.
Because spheres and hulls contain the robot, "free" is free for PyBullet too; an alarm may
be false, so it is settled by PyBullet for the alarmed link and body (or link pair) only.
``is_valid`` therefore gives the exact checker's answers, faster.

What stays exact: links no planned joint moves (the mobile base, ``panda_link0``) are
checked against the obstacles once per ``refresh()`` with PyBullet, and their boxes are
kept exactly as self-collision primitives; certification and execution monitoring use the
exact checker (``motion.certify``).

Counting: every configuration is one check in the exact checker's ``stats`` (shared),
whichever model answers it, so a query counts the same checks as with the exact checker.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import pybullet as p

from motion.spheres import kernel
from motion.certify import motion_bounds
from motion.collision import CollisionChecker, aabbs_overlap, grown_aabb
from motion.kinematics import JointChain
from motion.params import DEFAULT, MotionParams
from motion.spheres.pair_tables import pair_table, unplanned_key
from motion.spheres.primitives import Primitives, body_primitives, signed_distance
from motion.spheres.bounds import sphere_bounds
from motion.spheres.layout import GroupArrays, box_cells, held_group, link_group, pack, table_arrays
from motion.spheres.walk import check_many, first_alarm
from motion.spheres.build import link_name, robot_name, spheres_for

__all__ = ["SphereChecker", "box_cells"]

NEVER = 2 * kernel.NEVER  # threshold of a pair that is never checked


def _joint_limits(client: int, body: int, joints) -> tuple[np.ndarray, np.ndarray]:
    infos = [p.getJointInfo(body, j, physicsClientId=client) for j in joints]
    return np.array([i[8] for i in infos], float), np.array([i[9] for i in infos], float)


class SphereChecker:
    """Validity of configurations from spheres, exact where the spheres are not sure.

    ``exact``: the ``CollisionChecker`` this model stands in front of (it supplies the
    robot, joints, obstacles, held object, margins, self pairs and the shared check count).
    ``data``: sphere data (``spheres_for``); default: the stored data of the robot's URDF.
    ``params``: the motion tunables (``MotionParams.sphere_*``, ``held_cells_per_extent``).
    """

    def __init__(self, exact: CollisionChecker, *, data: dict | None = None, params: MotionParams = DEFAULT):
        self.exact = exact
        self.params = params
        self.client, self.body, self.joints = exact.client, exact.body, exact.joints
        self.stats = exact.stats  # one count for both models: budgets see every check
        self.fallbacks = 0  # configurations the spheres could not clear (asked of PyBullet)
        self.data = data if data is not None else spheres_for(self.client, self.body)
        self.limits = _joint_limits(self.client, self.body, self.joints)
        self._pose_key = None
        self.refresh()
        self._compile()

    def _compile(self) -> None:
        """Compile (or load from the cache) the kernel entry points now, while the model is
        set up: a first compile takes ~30 s, and inside a query it counted against the
        query's wall-clock safety net (with a cold cache a test's first query timed out)."""
        q = self.exact.configuration()
        self.alarm_count(q, first_only=True)
        self.alarms(q)
        first_alarm(np.atleast_2d(np.asarray(q, float)), 0, 1, *self._arguments, self._out)  # a motion's walk
        sphere_bounds(self).distances(q)  # certification's bounds

    # ------------------------------------------------------------ set-up
    def _build_groups(self) -> None:
        """One group per moving link (and the held object), laid out for the kernel."""
        self.groups: list = list(self.moving)
        groups = [link_group(self.client, self.body, self.chain, link,
                             np.asarray(self.data["links"][link_name(self.client, self.body, link)]["spheres"], float))
                  for link in self.moving]
        if self.exact.held is not None:
            self.groups.append(None)  # the held object
            groups.append(held_group(self.client, self.chain, self.exact.held, cells=self.params.held_cells_per_extent))
        self.layout = GroupArrays(groups)
        self.bound_centre, self.bound_radius = self.layout.bound_centre, self.layout.bound_radius

    def _build_self_pairs(self) -> None:
        """Robot-robot and held-robot pairs the exact checker checks, as sphere pairs, or (a
        pair that only one or two planned joints move apart) as an exact distance table."""
        exact = self.exact
        checked = {tuple(sorted(pair)) for pair in exact.self_pairs}
        spheres, tables = [], []
        for a in range(len(self.groups)):
            for b in range(a + 1, len(self.groups)):
                la, lb = self.groups[a], self.groups[b]
                if la is None or lb is None:
                    if (lb if la is None else la) not in exact._held_touch:
                        spheres.append((a, b, exact.margin))
                elif tuple(sorted((la, lb))) in checked:
                    table = self._table(la, lb)
                    if table is None:
                        spheres.append((a, b, 0.0))
                    elif np.min(table.bound) < 0.0:  # a table that never drops below 0 proves the pair apart
                        tables.append((la, lb, table))
        self.pair_a = np.array([a for a, _, _ in spheres], np.int64)
        self.pair_b = np.array([b for _, b, _ in spheres], np.int64)
        self.pair_threshold = np.array([t for _, _, t in spheres], float)
        self.tables = tables
        self._table_arrays = table_arrays([(self.groups.index(la), self.groups.index(lb), table)
                                           for la, lb, table in tables])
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
        state, slack_m = unplanned_key(self.client, self.body, self.joints, link_a, link_b)
        key = (robot_name(self.client, self.body), link_a, link_b, tuple(self.joints), state)
        with self.exact.preserved_state():
            return pair_table(self.exact, key, link_a, link_b, columns, rates, *self.limits,
                              slack_m=slack_m)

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
        self.threshold = self._thresholds(len(obstacles), own)
        self.blocked = self._fixed_links_blocked()
        self._arguments = self._kernel_arguments()

    def _thresholds(self, obstacle_count: int, own: Primitives) -> np.ndarray:
        """(G, P) distances below which group g and primitive k collide (``NEVER``: not checked)."""
        exact = self.exact
        checked = {tuple(sorted(pair)) for pair in exact.self_pairs}
        threshold = np.full((len(self.groups), len(self.primitives)), NEVER)
        for g, link in enumerate(self.groups):
            threshold[g, :obstacle_count] = exact.held_margin if link is None else exact.margin
            for k, owner in enumerate(own.owner):
                other = owner[1]
                if link is None:
                    threshold[g, obstacle_count + k] = exact.margin if other not in exact._held_touch else NEVER
                elif tuple(sorted((link, other))) in checked:
                    threshold[g, obstacle_count + k] = 0.0
        return threshold

    def _kernel_arguments(self) -> tuple[np.ndarray, np.ndarray]:
        """The kernel's two buffers (``sphere_kernel.SLOTS_F``/``SLOTS_I``), scratch included."""
        chain, prims, groups = self.chain, self.primitives, len(self.groups)
        layout = self.layout
        arrays = {
            "parent": chain.parent_frame, "from_joint": chain.parent_from_joint[:, :3, :], "axes": chain.axes,
            "prismatic": chain.prismatic, "prim_rotation": prims.rotation, "prim_centre": prims.centre,
            "prim_half": prims.half, "prim_cylinder": prims.cylinder, "prim_radius": prims.radius(),
            "threshold": self.threshold, "pair_a": self.pair_a, "pair_b": self.pair_b,
            "pair_threshold": self.pair_threshold, "params": np.array([self.params.sphere_hull_pad_m]),
            "limits": np.vstack(self.limits),
            "frames": np.zeros((len(self.joints), 3, 4)), "centres": np.zeros_like(layout.local),
            "bounds": np.zeros((groups, 3)), "points": np.zeros((layout.hull_vertices.shape[1], 3)),
            "work": np.zeros(48), "placed": np.zeros(groups), **layout.arrays(), **self._table_arrays,
        }
        self._out = np.zeros(groups * len(prims) + len(self.pair_links), np.uint8)
        self._obstacle = self._out[: groups * len(prims)].reshape(groups, len(prims))
        self._pairs = self._out[groups * len(prims):]
        return pack(arrays, kernel.SLOTS_F, kernel.SLOTS_I)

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
            box = grown_aabb(*p.getAABB(self.body, link, physicsClientId=self.client), margin)
            for obstacle, obstacle_box in self.exact._obstacle_boxes.items():
                if aabbs_overlap(box, obstacle_box) and p.getClosestPoints(
                        self.body, obstacle, margin, linkIndexA=link, physicsClientId=self.client):
                    return True
        return False

    # ------------------------------------------------------------ checks
    def alarm_count(self, q, *, first_only: bool = False) -> int:
        """The sphere test of one configuration: the number of alarms (0 proves it free, -1:
        outside the joint limits, not tested); the alarms are left in ``self._obstacle`` (G, P)
        and ``self._pairs``. ``first_only``: stop at the first alarm (then only it is left)."""
        return kernel.check_configuration(np.asarray(q, float), *self._arguments, self._out, first_only)

    def alarms(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Sphere alarms at configurations ``q`` (N, F): (N,) bool "may touch an obstacle" and
        (N, pairs) bool "this robot-robot (or held-robot) pair may touch". No alarm is a proof
        of freedom; an alarm may be false (the spheres are larger than the links)."""
        q = np.ascontiguousarray(np.atleast_2d(np.asarray(q, float)))
        obstacle = np.zeros(len(q), np.uint8)
        pairs = np.zeros((len(q), len(self.pair_links)), np.uint8)
        check_many(q, *self._arguments, self._out, obstacle, pairs)
        return obstacle.astype(bool) | bool(self.blocked), pairs.astype(bool)

    def spheres_collide(self, q) -> np.ndarray:
        """(N,) bool: any sphere alarm at configurations ``q`` (False proves the configuration free)."""
        obstacle, pairs = self.alarms(q)
        return obstacle | pairs.any(axis=1)

    def is_valid(self, q: Sequence[float]) -> bool:
        """The exact checker's answer at ``q``: from the spheres when they clear it; else from
        PyBullet, for the alarmed links, bodies and pairs only."""
        alarmed = 0 if self.blocked else self.alarm_count(q, first_only=True)
        if self.blocked or alarmed < 0:  # every q collides, or q is outside the joint limits
            return self.exact.is_valid(q)  # counts its check itself
        self.stats.checks += 1
        if not alarmed:
            return True
        # most alarms are true collisions: PyBullet on the first one usually decides; a false
        # first alarm needs all alarms (the test again, in full) before the configuration is free
        self.fallbacks += 1
        self.exact.set_configuration(q)
        asked = self._asked()
        if self._touching(asked):
            return False
        self.alarm_count(q)
        return not self._touching(self._asked() - asked)

    def link_boxes(self, q: Sequence[float]) -> list:
        """The exact checker's ``link_boxes(q)`` (where the arm's links would be)."""
        return self.exact.link_boxes(q)

    def colliding_bodies(self, q: Sequence[float]) -> set[int]:
        """The exact checker's ``colliding_bodies(q)``: none when the spheres clear ``q`` (one
        check, no PyBullet), else PyBullet's."""
        if self.blocked or self.alarm_count(q, first_only=True) != 0:
            return self.exact.colliding_bodies(q)  # counts its check itself
        self.stats.checks += 1
        return set()

    def states_valid(self, configurations: np.ndarray, budget=None) -> bool:
        """Are all ``configurations`` (N, F) valid (the exact checker's answers)? Walked in the
        given order, stopping at the first invalid one. Each state walked is one check and
        passes ``budget`` (a ``CheckBudget``) like a single check would: the states the
        budget would refuse are not walked, and the first of them makes the answer False.
        The states the spheres clear are walked in one compiled call (``first_alarm``)."""
        configurations = np.ascontiguousarray(np.atleast_2d(np.asarray(configurations, float)))
        total = len(configurations)
        allowed = total if budget is None else budget.runs_at_most(total)
        valid, n = True, 0
        while valid and n < allowed:
            first = n if self.blocked else first_alarm(configurations, n, allowed, *self._arguments, self._out)
            self.stats.checks += first - n  # the states the spheres cleared
            valid = first == allowed or self.is_valid(configurations[first])
            n = min(first + 1, allowed)
        if budget is not None:
            budget.settle()
        return valid and allowed == total  # a state the budget refused is not valid

    def _asked(self) -> set:
        """The questions for PyBullet the alarms of the last test raise: ("body", group, owner)
        per alarmed group and owner of primitives, ("pair", k) per alarmed pair."""
        owners = self.primitives.owner
        questions = {("body", int(g), owners[k]) for g, k in zip(*np.nonzero(self._obstacle))}
        return questions | {("pair", int(k)) for k in np.flatnonzero(self._pairs)}

    def _touching(self, questions: set) -> bool:
        """Does PyBullet say any of ``questions`` touches (the robot at the configuration tested)?"""
        for question in questions:
            if question[0] == "pair":
                touching = self._pair_touching(question[1])
            else:
                touching = self._group_touching(self.groups[question[1]], question[2])
            if touching:
                return True
        return False

    def _group_touching(self, link, owner) -> bool:
        """PyBullet's answer for one group (a link, or the held object: None) and one owner of
        primitives (an obstacle body, or ("link", L) a robot link no planned joint moves)."""
        exact, client = self.exact, self.client
        if isinstance(owner, tuple):
            other = owner[1]
            if link is None:
                return bool(p.getClosestPoints(exact.held.body, self.body, exact.margin, linkIndexB=other,
                                               physicsClientId=client))
            return bool(p.getClosestPoints(self.body, self.body, 0.0, linkIndexA=link, linkIndexB=other,
                                           physicsClientId=client))
        if link is None:
            return bool(p.getClosestPoints(exact.held.body, owner, exact.held_margin, physicsClientId=client))
        return bool(p.getClosestPoints(self.body, owner, exact.margin, linkIndexA=link, physicsClientId=client))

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
