"""Better arm paths: shortcutting to convergence within a count of checks,
a planner range from the query's scale, IK that prefers the near solution; on the real
mobile Panda in front of grocery.yaml's display_1."""

from __future__ import annotations


import numpy as np
import pytest

from motion import ArmMotionPlanner, ArmPlanning, CheckBudget
from motion.arm.simplify import RANGE_FRACTION, RANGE_MAX_RAD, RANGE_MIN_RAD, planner_range
from sim import SimWorld
from tests.motion.conftest import approach_queries, fine_check, side_grasp

SHELF = "display_1"
NEAR_RAD = 1.5  # pregrasp -> grasp, max over joints (tests/motion/test_near_ik.py's bound)
SEEDS = range(4)


def _length(path) -> float:
    return float(sum(np.linalg.norm(np.subtract(b, a)) for a, b in zip(path, path[1:])))


@pytest.fixture(scope="module")
def grocery():
    """The world, and two queries OMPL must solve: ready -> coffee_can_1's pregrasp, and its
    pregrasp -> grasp (0.1 m into the shelf), the straight segment not tried."""
    with SimWorld("grocery") as world:
        full, near, ready, pre, grasp = approach_queries(world, "coffee_can_1", SHELF)
        yield world, {"reach": (full, ready, pre), "approach": (near, pre, grasp)}


def _plan(queries, name, seed, **options):
    checker, start, goal = queries[name]
    options.setdefault("try_direct", False)
    return ArmMotionPlanner(checker, seed=seed, **options).plan(start, goal)


@pytest.mark.parametrize("name", ["reach", "approach"])
def test_converged_paths_are_no_longer_than_one_pass_and_certified(grocery, name):
    _, queries = grocery
    gains = []
    for seed in SEEDS:
        single = _plan(queries, name, seed, simplify_passes=1)
        converged = _plan(queries, name, seed)
        assert single.solved and converged.solved, (seed, single.status, converged.status)
        assert converged.certified and converged.min_clearance_m >= 0.0
        assert _length(converged.path) <= _length(single.path) + 1e-9, seed
        assert not fine_check(queries[name][0], converged.path), f"seed {seed}: a certified path collides"
        gains.append(_length(single.path) - _length(converged.path))
    if name == "reach":  # a long move: further passes do shorten it (a 0.1 m approach may be straight already)
        assert max(gains) > 0.01, gains


def test_seeded_runs_give_identical_paths(grocery):
    _, queries = grocery
    for name in queries:
        first, second = _plan(queries, name, 7), _plan(queries, name, 7)
        assert first.solved and first.validity_checks == second.validity_checks
        assert len(first.path) == len(second.path)
        for a, b in zip(first.path, second.path):
            np.testing.assert_array_equal(a, b)


def test_simplification_is_bounded_by_its_own_count_of_checks(grocery):
    _, queries = grocery
    roomy = _plan(queries, "reach", 0)
    tight = _plan(queries, "reach", 0, simplify_checks=1)
    assert roomy.solved and tight.solved and tight.certified  # refused checks only leave shortcuts untaken
    assert tight.validity_checks < roomy.validity_checks
    assert _length(tight.path) >= _length(roomy.path) - 1e-9


def test_the_planner_range_follows_the_query(grocery):
    _, queries = grocery
    default = None
    for name in ("approach", "reach"):
        checker, start, goal = queries[name]
        planner = ArmMotionPlanner(checker, seed=0)
        budget = CheckBudget(lambda: checker.checks, max_checks=10, safety_time_s=30.0)
        setup, _ = planner._setup(start, goal, budget)
        default = 0.2 * setup.getSpaceInformation().getMaximumExtent()
        distance = float(np.linalg.norm(goal - start))
        expected = min(default, RANGE_MAX_RAD, max(RANGE_MIN_RAD, RANGE_FRACTION * distance))
        assert setup.getPlanner().getRange() == pytest.approx(expected)
        if name == "approach":  # a short move inside the shelf: short steps, not OMPL's 2.68 rad
            assert setup.getPlanner().getRange() < 0.5 * default
        off, _ = ArmMotionPlanner(checker, seed=0, range_fraction=None)._setup(start, goal, budget)
        assert off.getPlanner().getRange() == 0.0  # OMPL configures its default at setup
        single, _ = ArmMotionPlanner(checker, seed=0, planner="RRT")._setup(start, goal, budget)
        uncapped = min(default, max(RANGE_MIN_RAD, RANGE_FRACTION * distance))  # no goal tree: no cap
        assert single.getPlanner().getRange() == pytest.approx(uncapped)
        if name == "reach":
            assert uncapped > RANGE_MAX_RAD >= setup.getPlanner().getRange()
    assert planner_range(0.49, default=default) == pytest.approx(0.245)
    assert planner_range(100.0, default=default) == pytest.approx(RANGE_MAX_RAD)  # narrow shelf passages
    assert planner_range(100.0, default=default, maximum=100.0) == pytest.approx(default)
    assert planner_range(0.0, default=default) == RANGE_MIN_RAD


def test_bad_simplification_options_are_rejected(grocery):
    _, queries = grocery
    checker = queries["reach"][0]
    for options in ({"simplify_passes": 0}, {"simplify_passes": 1.5}, {"simplify_checks": 0},
                    {"range_fraction": 0.0}, {"range_fraction": -1.0}):
        with pytest.raises(ValueError, match=next(iter(options))):
            ArmMotionPlanner(checker, **options)


def test_ik_picks_the_near_grasp_of_juice_bottle_1(grocery):
    """A measured case of the benchmark: its grasp was a wrist flip (6.82 rad) from its pregrasp."""
    world, _ = grocery
    motion = ArmPlanning(world.robot, world)
    pre_pose, grasp_pose = side_grasp(world, "juice_bottle_1", SHELF)
    pre, grasp = motion.ik_approach(pre_pose, grasp_pose, motion.checker(),
                                    motion.checker(exclude=["juice_bottle_1"]), seed=0)
    assert pre.q is not None and grasp.q is not None
    assert np.max(np.abs(grasp.q - pre.q)) <= NEAR_RAD
