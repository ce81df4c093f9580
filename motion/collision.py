"""Collision checking of a PyBullet body at joint configurations (the AM's validity checker).

Generic over a body: the caller names the joints to plan over and the obstacle bodies,
so the same checker serves the mobile Panda (arm joints, base joints) and the fixed
Panda. The checker only *sets* joint states (``resetJointStatesMultiDof``) and asks for
closest points: it never steps the physics, so it is safe to use inside a live world as
long as the caller restores the state (``preserved_state``; the planners do).

Why ``getClosestPoints`` and not ``performCollisionDetection`` + ``getContactPoints``:
contact points are not generated between sleeping bodies, and a settled simulated world
puts the robot and the furniture to sleep, so contacts would be silently missed. Closest
points ignore sleeping and collision filters. An AABB pre-filter keeps the number of
narrow-phase calls small (obstacles are static while planning: their AABBs are cached and
recomputed by ``refresh()``, which every plan calls).
"""

from __future__ import annotations

import contextlib
import itertools
from dataclasses import dataclass, field
from typing import Iterable, Iterator, Sequence

import numpy as np
import pybullet as p

from core.errors import BackendError
from core.geometry import Pose
from motion.aabb import AABB, aabbs_overlap, grown_aabb, union_of


def is_fixed(client: int, body: int) -> bool:
    """Whether ``body`` can be neither moved by the robot nor move: no joints, no mass
    (furniture, the floor)."""
    return (p.getNumJoints(body, physicsClientId=client) == 0
            and p.getDynamicsInfo(body, -1, physicsClientId=client)[0] == 0.0)


@dataclass(frozen=True)
class HeldObject:
    """An object rigidly attached to a robot link while it is held.

    ``link_from_object`` maps object coordinates into the link frame (the grasp).
    ``touch_links`` are robot links allowed to touch the object (the hand and fingers);
    ``None`` means every link rigidly attached to the holding link (no planned joint
    between them): their contact with the object cannot change while planning.
    """

    body: int
    link: int
    link_from_object: Pose
    touch_links: frozenset[int] | None = None


@dataclass
class Clearance:
    """Signed distances at one configuration, each capped at ``cap`` (metres).

    ``links``: robot link -> (distance to the nearest obstacle, that obstacle's body id);
    ``held``: the same for the held object (key ``None`` in ``links`` is never used);
    ``pairs``: checked self-collision pair -> distance; ``held_links``: robot link -> its
    distance to the held object. Missing entries are farther than ``cap``.
    """

    cap: float
    links: dict[int, tuple[float, int]] = field(default_factory=dict)
    held: tuple[float, int] | None = None
    pairs: dict[tuple[int, int], float] = field(default_factory=dict)
    held_links: dict[int, float] = field(default_factory=dict)

    @property
    def minimum(self) -> float:
        """The smallest distance of all (``cap`` when nothing is nearer)."""
        values = [d for d, _ in self.links.values()] + list(self.pairs.values()) + list(self.held_links.values())
        if self.held is not None:
            values.append(self.held[0])
        return min([self.cap, *values])


@dataclass
class CollisionStats:
    """How much checking was done (the benchmark reports checks per second)."""

    checks: int = 0
    seconds: float = 0.0


class CollisionChecker:
    """Says whether a configuration of ``joints`` of ``body`` is free of collisions.

    Parameters
    ----------
    client, body: the PyBullet client id and the robot's body id.
    joints: the joint indices a configuration ``q`` assigns, in order.
    obstacles: body ids the robot (and the held object) must not touch.
    self_collision: also check pairs of robot links that can move relative to each
        other and are not adjacent in the tree (pairs that always touch are skipped).
    held: an object carried by the robot, checked against obstacles and the robot.
    ignore_pairs: extra pairs of robot link indices to skip in self-collision checks.
    margin: a distance below which the robot (or held object) and an obstacle count as
        colliding (metres, >= 0). Self collisions use no margin: the Panda's own links
        pass within a centimetre of each other in ordinary configurations.
    held_margin: the same for the held object only (its pose in the hand is believed, not
        known): the carried object keeps this distance from obstacles while the robot's
        own links, which stand close to the floor and to the furniture it serves, do not
        need to. The held object uses the larger of ``margin`` and ``held_margin``.

    ``is_valid`` and ``colliding_bodies`` leave the robot at the checked ``q`` (that is
    what makes them cheap); wrap direct use in ``preserved_state()``.
    """

    def __init__(
        self,
        client: int,
        body: int,
        joints: Sequence[int],
        *,
        obstacles: Iterable[int],
        self_collision: bool = True,
        held: HeldObject | None = None,
        ignore_pairs: Iterable[tuple[int, int]] = (),
        margin: float = 0.0,
        held_margin: float = 0.0,
    ):
        self.client = int(client)
        self.body = int(body)
        self.joints = [int(j) for j in joints]
        num_joints = p.getNumJoints(self.body, physicsClientId=self.client)
        for joint in self.joints:
            if not 0 <= joint < num_joints:
                raise BackendError(f"body {self.body}: joint index {joint} out of range 0..{num_joints - 1}")
        if margin < 0:
            raise ValueError(f"margin: expected a distance >= 0, got {margin}")
        self.margin = float(margin)
        if held_margin < 0:
            raise ValueError(f"held_margin: expected a distance >= 0, got {held_margin}")
        self.held_margin = max(self.margin, float(held_margin))
        self.held = held
        self.obstacles = [int(o) for o in obstacles if int(o) != self.body and (held is None or int(o) != held.body)]
        self.stats = CollisionStats()
        self._parents = {j: p.getJointInfo(self.body, j, physicsClientId=self.client)[16] for j in range(num_joints)}
        self.links = [link for link in range(-1, num_joints) if p.getCollisionShapeData(self.body, link, physicsClientId=self.client)]
        self._ignored = {tuple(sorted(pair)) for pair in ignore_pairs}
        self.self_pairs = self._self_collision_pairs() if self_collision else []
        self._held_touch = self._touch_links(held) if held is not None else frozenset()
        self._obstacle_boxes: dict[int, AABB] = {}
        self.refresh()

    # ----------------------------------------------------------------- set-up
    def _ancestors(self, link: int) -> list[int]:
        chain = []
        while link != -1:
            chain.append(link)
            link = self._parents[link]
        return chain

    def _moving_joints(self, link: int) -> frozenset[int]:
        """The planned joints between the root and ``link``: they decide its pose."""
        planned = set(self.joints)
        return frozenset(j for j in self._ancestors(link) if j in planned)

    def _collision_parent(self, link: int) -> int | None:
        """The nearest ancestor with collision geometry (links without shapes are skipped)."""
        parent = self._parents.get(link, None) if link != -1 else None
        while parent is not None:
            if parent in self.links:
                return parent
            parent = self._parents[parent] if parent != -1 else None
        return None

    def _self_collision_pairs(self) -> list[tuple[int, int]]:
        """Link pairs worth checking: they move relative to each other and are not adjacent.

        A pair whose relative pose no planned joint changes (hand and fingers, the base
        and the arm's first link on a mobile robot) has a constant status, and adjacent
        links touch at their joint by construction: both are skipped, like MoveIt's
        "adjacent" and "always in collision" entries. ``ignore_pairs`` adds more.
        """
        pairs = []
        for a, b in itertools.combinations(self.links, 2):
            if (a, b) in self._ignored:
                continue
            if self._moving_joints(a) == self._moving_joints(b):
                continue
            if self._collision_parent(a) == b or self._collision_parent(b) == a:
                continue
            pairs.append((a, b))
        return pairs

    def _touch_links(self, held: HeldObject) -> frozenset[int]:
        if held.touch_links is not None:
            return frozenset(held.touch_links)
        rigid = self._moving_joints(held.link)
        return frozenset(link for link in self.links if self._moving_joints(link) == rigid)

    def _body_aabb(self, body: int) -> AABB:
        count = p.getNumJoints(body, physicsClientId=self.client)
        return union_of(grown_aabb(*p.getAABB(body, link, physicsClientId=self.client), self.margin) for link in range(-1, count))

    def refresh(self) -> None:
        """Re-read the obstacles' bounding boxes (call after obstacles moved)."""
        self._obstacle_boxes = {o: self._body_aabb(o) for o in self.obstacles}

    # ----------------------------------------------------------------- state
    def set_configuration(self, q: Sequence[float]) -> None:
        """Put the robot (and the held object) at ``q`` without stepping physics."""
        if len(q) != len(self.joints):
            raise ValueError(f"configuration: expected {len(self.joints)} values for joints {self.joints}, got {len(q)}")
        p.resetJointStatesMultiDof(self.body, self.joints, [[float(v)] for v in q], physicsClientId=self.client)
        if self.held is not None:
            self._place_held()

    def configuration(self) -> np.ndarray:
        states = p.getJointStates(self.body, self.joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def _place_held(self) -> None:
        state = p.getLinkState(self.body, self.held.link, computeForwardKinematics=True, physicsClientId=self.client)
        world_from_link = Pose(tuple(state[4]), tuple(state[5]))
        world_from_object = world_from_link.compose(self.held.link_from_object)
        p.resetBasePositionAndOrientation(
            self.held.body, world_from_object.position, world_from_object.orientation, physicsClientId=self.client
        )

    @contextlib.contextmanager
    def preserved_state(self) -> Iterator[None]:
        """Restore the planned joints and the held object's pose on exit."""
        q = self.configuration()
        held_pose = (
            p.getBasePositionAndOrientation(self.held.body, physicsClientId=self.client) if self.held is not None else None
        )
        try:
            yield
        finally:
            p.resetJointStatesMultiDof(self.body, self.joints, [[float(v)] for v in q], physicsClientId=self.client)
            if held_pose is not None:
                p.resetBasePositionAndOrientation(self.held.body, *held_pose, physicsClientId=self.client)

    # ----------------------------------------------------------------- checks
    def _link_boxes(self, body: int, links: Iterable[int]) -> dict[int, AABB]:
        client, margin = self.client, self.margin
        return {link: grown_aabb(*p.getAABB(body, link, physicsClientId=client), margin) for link in links}

    def _touching(self, body_a: int, body_b: int, link_a: int | None = None, link_b: int | None = None,
                  distance: float | None = None) -> bool:
        kwargs = {}
        if link_a is not None:
            kwargs["linkIndexA"] = link_a
        if link_b is not None:
            kwargs["linkIndexB"] = link_b
        distance = self.margin if distance is None else distance
        return bool(p.getClosestPoints(body_a, body_b, distance, physicsClientId=self.client, **kwargs))

    def _collisions(self, q: Sequence[float], *, first_only: bool) -> set[int]:
        """Body ids in collision at ``q`` (the robot's own id for a self collision)."""
        self.stats.checks += 1
        self.set_configuration(q)
        hits: set[int] = set()
        boxes = self._link_boxes(self.body, self.links)
        robot_box = union_of(boxes.values())
        for obstacle, box in self._obstacle_boxes.items():
            if aabbs_overlap(robot_box, box) and self._touching(self.body, obstacle):
                hits.add(obstacle)
                if first_only:
                    return hits
        for a, b in self.self_pairs:
            if aabbs_overlap(boxes[a], boxes[b]) and self._touching(self.body, self.body, a, b, distance=0.0):
                hits.add(self.body)
                if first_only:
                    return hits
                break
        if self.held is not None:
            hits |= self._held_collisions(boxes, first_only=first_only)
        return hits

    def _held_collisions(self, robot_boxes: dict[int, AABB], *, first_only: bool) -> set[int]:
        hits: set[int] = set()
        extra = self.held_margin - self.margin    # the obstacle boxes already carry ``margin``
        held_box = self._body_aabb(self.held.body)
        if extra > 0:
            held_box = grown_aabb(held_box[:3], held_box[3:], extra)
        for obstacle, box in self._obstacle_boxes.items():
            if aabbs_overlap(held_box, box) and self._touching(self.held.body, obstacle, distance=self.held_margin):
                hits.add(obstacle)
                if first_only:
                    return hits
        for link, box in robot_boxes.items():
            if link in self._held_touch or not aabbs_overlap(held_box, box):
                continue
            if self._touching(self.held.body, self.body, None, link):
                hits.add(self.body)
                break
        return hits

    def clearance(self, q: Sequence[float], cap: float) -> Clearance:
        """Distances at ``q`` between the robot (and held object) and the obstacles, and of the
        checked self-collision and held-object pairs, capped at ``cap`` metres (one check).

        The same AABB prefilter and pair lists as ``is_valid``, with boxes grown to ``cap``;
        what is nearer than ``cap`` is measured with ``getClosestPoints(distance=cap)``.
        """
        self.stats.checks += 1
        self.set_configuration(q)
        cap = float(cap)
        report = Clearance(cap)
        client, grow = self.client, cap - self.margin  # the cached obstacle boxes carry ``margin``
        boxes = {link: grown_aabb(*p.getAABB(self.body, link, physicsClientId=client), cap) for link in self.links}
        robot_box = union_of(boxes.values())
        held_box = None
        if self.held is not None:
            held_box = self._body_aabb(self.held.body)
            held_box = grown_aabb(held_box[:3], held_box[3:], max(grow, 0.0))
        for obstacle, box in self._obstacle_boxes.items():
            box = grown_aabb(box[:3], box[3:], max(grow, 0.0))
            if aabbs_overlap(robot_box, box):
                for point in p.getClosestPoints(self.body, obstacle, cap, physicsClientId=client):
                    link, distance = point[3], point[8]
                    if link not in report.links or distance < report.links[link][0]:
                        report.links[link] = (distance, obstacle)
            if held_box is not None and aabbs_overlap(held_box, box):
                for point in p.getClosestPoints(self.held.body, obstacle, cap, physicsClientId=client):
                    if report.held is None or point[8] < report.held[0]:
                        report.held = (point[8], obstacle)
        for a, b in self.self_pairs:
            if aabbs_overlap(boxes[a], boxes[b]):
                points = p.getClosestPoints(self.body, self.body, cap, linkIndexA=a, linkIndexB=b, physicsClientId=client)
                if points:
                    report.pairs[(a, b)] = min(point[8] for point in points)
        if held_box is not None:
            for link, box in boxes.items():
                if link in self._held_touch or not aabbs_overlap(held_box, box):
                    continue
                points = p.getClosestPoints(self.held.body, self.body, cap, linkIndexB=link, physicsClientId=client)
                if points:
                    report.held_links[link] = min(point[8] for point in points)
        return report

    def hand_hits(self, q: Sequence[float], link: int, *, position_slack: float = 0.0,
                  angle_slack: float = 0.0) -> set[int]:
        """Fixed obstacles (jointless, mass 0: furniture, floor) that the parts ``link``
        carries rigidly (links the planned joints place as they place ``link``: hand, fingers,
        flange; the held object) overlap at ``q`` beyond the slack: any configuration putting
        ``link`` within ``position_slack`` m and ``angle_slack`` rad of there hits them too.
        Part of the check that found ``q`` colliding, not a check of its own."""
        self.set_configuration(q)
        decided_by = self._moving_joints(link)
        parts = self._link_boxes(self.body, [l for l in self.links if self._moving_joints(l) == decided_by])
        origin = np.asarray(p.getLinkState(self.body, link, computeForwardKinematics=True,
                                           physicsClientId=self.client)[4])

        def depth(box) -> float:
            """Nearer than this, the part is so in every such pose: it moves by at most the
            slack at its farthest corner from ``link``'s origin."""
            lever = max(float(np.linalg.norm(np.asarray(box[3 * k:3 * k + 3]) - origin)) for k in (0, 1))
            return self.margin - (position_slack + angle_slack * lever)

        def overlaps(body: int, obstacle: int, part: int | None, box) -> bool:
            kwargs = {"linkIndexA": part} if part is not None else {}
            points = p.getClosestPoints(body, obstacle, self.margin, physicsClientId=self.client, **kwargs)
            return any(point[8] <= depth(box) for point in points)

        hits: set[int] = set()
        held_box = self._body_aabb(self.held.body) if self.held is not None else None
        for obstacle, box in self._obstacle_boxes.items():
            if not self._fixed(obstacle):
                continue
            if any(aabbs_overlap(part_box, box) and overlaps(self.body, obstacle, part, part_box)
                   for part, part_box in parts.items()):
                hits.add(obstacle)
            elif held_box is not None and aabbs_overlap(held_box, box) and overlaps(self.held.body, obstacle, None,
                                                                                     held_box):
                hits.add(obstacle)
        return hits

    def _fixed(self, body: int) -> bool:
        known = self.__dict__.setdefault("_fixed_bodies", {})
        if body not in known:
            known[body] = is_fixed(self.client, body)
        return known[body]

    def is_valid(self, q: Sequence[float]) -> bool:
        """True when the robot at ``q`` touches no obstacle, itself, or (holding) the held object."""
        return not self._collisions(q, first_only=True)

    def colliding_bodies(self, q: Sequence[float]) -> set[int]:
        """Every body in collision at ``q``; the robot's own id stands for a self collision."""
        return self._collisions(q, first_only=False)

    def link_boxes(self, q: Sequence[float]) -> list[AABB]:
        """The robot links' bounding boxes (grown by the margin) at ``q``: where the arm
        would be; the planned state is restored. Not a validity check (not counted)."""
        with self.preserved_state():
            self.set_configuration(q)
            return list(self._link_boxes(self.body, self.links).values())

    @property
    def checks(self) -> int:
        return self.stats.checks
