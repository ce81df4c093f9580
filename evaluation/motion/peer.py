"""The peer planner of the arm-motion benchmark: pybullet-planning's ``plan_joint_motion`` (birrt + smoothing).

caelan's pybullet-planning (PyPI ``pybullet-planning``, the optional ``peers`` extra that
``make bench`` installs) plans in the same process on the same PyBullet bodies. What its
``plan_joint_motion(body, joints, end_conf, obstacles, attachments, self_collisions,
disabled_collisions, ..., **kwargs)`` does, read from 0.6.1's source, and how it is driven here:

- It plans from the robot's *current* joint positions; the start is set first.
- ``obstacles`` are body ids; each moving link (the links below the planned joints) is
  tested against every link of each with ``getClosestPoints(max_distance=0)``, as our judge
  does. ``attachments`` (held objects) are empty: no query here carries an object.
- ``self_collisions=True`` tests moving links against fixed ones and moving pairs with
  different planned ancestors, less direct parent/child pairs and ``disabled_collisions``.
  On the mobile Panda its pairs between links with collision shapes are exactly the judge's
  (52; our ``CollisionChecker`` has the same); the others (64) involve a link without a
  shape, can never collide, and are passed as ``disabled_collisions`` (that only saves calls),
  so the peer tests the judge's self-collision pairs.
- The rest of ``**kwargs`` goes to ``birrt`` (``random_restarts`` over ``rrt_connect``, then
  ``smooth_path``): ``max_time`` is **wall-clock seconds** (``time.time()``) for the whole
  call, planning and smoothing; ``max_iterations`` (default 20 per attempt), ``restarts``
  (default 2) and ``smooth`` (default 20 shortcut iterations). Here ``max_iterations`` is
  unbounded and restarts and smoothing keep their defaults, so ``max_time`` is the peer's
  only limit: the only wall-clock limit of the benchmark (our planners stop on a count of
  validity checks). The edges are stepped at 0.05 rad (``DEFAULT_RESOLUTION``, L2 norm).
- Its samples come from ``numpy.random`` and its smoothing from ``random``: both are seeded
  with the query's seed. A wall-clock limit makes the peer's result depend on machine load.
- pybullet-planning talks to PyBullet client 0 (``CLIENT``, imported by value in its
  modules), so the world must be the process's first connection.

The peer's validity checks are counted by wrapping its collision function (one call = one
check, joint-limit rejections included). Its ``get_collision_fn`` is built once per obstacle
set, outside the timed call, as our ``CollisionChecker`` is.
"""

from __future__ import annotations

import random
import time
from dataclasses import dataclass

import numpy as np

from core.errors import BackendError

PEER_NAME = "pybullet-planning"
DEFAULT_PEER_MAX_TIME_S = 5.0


def peer_status() -> str | None:
    """None when the peer can be imported, else why not (the benchmark prints it and goes on)."""
    try:
        import pybullet_planning  # noqa: F401
    except Exception as error:  # ImportError, or a broken install of one of its dependencies
        return (f"{PEER_NAME} is not installed ({type(error).__name__}: {error}); "
                "`make bench` installs it (pip install -e '.[peers]'); the peer's rows are left out")
    return None


def peer_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(PEER_NAME)
    except PackageNotFoundError:
        import pybullet_planning

        return getattr(pybullet_planning, "__version__", "unknown")


@dataclass
class PeerResult:
    """One peer call: its path (None when it found none), seconds and validity checks."""

    path: list | None
    planning_time_s: float
    validity_checks: int

    @property
    def solved(self) -> bool:
        return self.path is not None


class PeerPlanner:
    """``plan_joint_motion`` of pybullet-planning on ``robot``'s arm, one collision function per obstacle set."""

    def __init__(self, robot, judged_self_pairs, *, max_time_s: float = DEFAULT_PEER_MAX_TIME_S):
        import pybullet_planning as pp
        from pybullet_planning.interfaces.robots.link import get_self_link_pairs

        if robot.client != 0:
            raise BackendError(f"{PEER_NAME} drives PyBullet client 0 only; the world is client {robot.client}")
        if not max_time_s > 0:
            raise ValueError(f"peer max_time_s: expected seconds > 0, got {max_time_s!r}")
        self.pp, self.robot, self.max_time_s = pp, robot, float(max_time_s)
        self.joints = list(robot.arm_joints)
        judged = {tuple(sorted(pair)) for pair in judged_self_pairs}
        theirs = get_self_link_pairs(robot.body, self.joints)
        self.disabled = {pair for pair in theirs if tuple(sorted(pair)) not in judged}
        self._functions: dict[tuple[int, ...], tuple] = {}
        self.checks = 0

    def _planning_functions(self, obstacles: tuple[int, ...]):
        if obstacles not in self._functions:
            pp, body, joints = self.pp, self.robot.body, self.joints
            collision = pp.get_collision_fn(body, joints, obstacles=list(obstacles), attachments=[],
                                            self_collisions=True, disabled_collisions=self.disabled)

            def counted(q, diagnosis=False):
                self.checks += 1
                return collision(q, diagnosis)

            self._functions[obstacles] = (pp.get_sample_fn(body, joints), pp.get_distance_fn(body, joints),
                                          pp.get_extend_fn(body, joints), counted)
        return self._functions[obstacles]

    def plan(self, start, goal, obstacles: tuple[int, ...], seed: int) -> PeerResult:
        """What ``plan_joint_motion`` does (check the ends, then ``birrt``), with the counted collision function."""
        from pybullet_planning.interfaces.planner_interface.joint_motion_planning import check_initial_end
        from pybullet_planning.motion_planners import birrt

        sample_fn, distance_fn, extend_fn, collision_fn = self._planning_functions(tuple(obstacles))
        saved = self.robot.arm_configuration()
        self.pp.set_joint_positions(self.robot.body, self.joints, [float(v) for v in start])
        random.seed(seed)
        np.random.seed(seed % 2**32)
        checks0, began = self.checks, time.perf_counter()
        try:
            start_conf = self.pp.get_joint_positions(self.robot.body, self.joints)
            path = None
            if check_initial_end(start_conf, tuple(float(v) for v in goal), collision_fn):
                path = birrt(start_conf, tuple(float(v) for v in goal), distance_fn, sample_fn, extend_fn,
                             collision_fn, max_time=self.max_time_s, max_iterations=float("inf"))
        finally:
            seconds = time.perf_counter() - began
            self.robot.set_arm_configuration(saved)
        return PeerResult(None if path is None else [np.asarray(q, float) for q in path], seconds,
                          self.checks - checks0)
