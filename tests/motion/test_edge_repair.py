"""A path whose edge certification refuses is repaired there, not planned again from scratch
(``ArmMotionPlanner._repaired``): the certified edges before it stay, OMPL plans only the
refused edge (finer checks), and the result is certified; on the real mobile Panda in front
of grocery.yaml's display_1 (ready -> coffee_can_1's pregrasp, whose straight line hits the shelf)."""

from __future__ import annotations


import numpy as np
import pytest

from motion import ArmMotionPlanner, CheckBudget
from motion.arm.planner import seed_ompl
from motion.certify import certify_path
from sim import SimWorld
from tests.motion.conftest import approach_queries, fine_check

SHELF = "display_1"


@pytest.fixture(scope="module")
def reach():
    """(checker, ready, coffee_can_1's pregrasp), as in tests/motion/test_paths.py."""
    with SimWorld("grocery") as world:
        full, _, ready, pre, _ = approach_queries(world, "coffee_can_1", SHELF)
        yield full, ready, pre


def test_a_refused_edge_is_replanned_alone_and_the_edges_before_it_kept(reach):
    checker, start, goal = reach
    mid = start + 0.1 * (goal - start)
    vertices = [start, mid, goal]
    refused = certify_path(checker, vertices)
    assert not refused.certified and refused.edge == 1 and refused.reason == "clearance"
    planner = ArmMotionPlanner(checker, seed=0)
    with checker.preserved_state():
        checker.refresh()
        planner.validity = planner._validity_checker()
        seed_ompl(0)
        budget = CheckBudget(lambda: checker.checks, max_checks=4000, safety_time_s=30.0)
        repaired, certificate = planner._repaired(vertices, refused, budget, planner.resolution / 4.0)
    assert certificate.certified and certificate.min_clearance_m >= 0.0
    assert len(repaired) > 3  # the refused edge became a detour
    for kept, expected in zip(repaired[:2], (start, mid)):  # the certified edge before it is kept
        np.testing.assert_array_equal(kept, expected)
    np.testing.assert_array_equal(repaired[-1], goal)
    assert certify_path(checker, repaired).certified
    assert not fine_check(checker, repaired)
