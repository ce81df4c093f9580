"""The motion tunables in one validated object: defaults, overrides, named errors, and a
planner that takes its budget from them."""

from __future__ import annotations

import pytest

from core.errors import OptionError
from core.geometry import Pose
from motion import DEFAULT_MAX_CHECKS, ArmMotionPlanner, MotionStatus
from motion.params import DEFAULT, MotionParams


def test_the_importable_names_are_the_defaults():
    assert DEFAULT_MAX_CHECKS == DEFAULT.max_checks_per_query == MotionParams().max_checks_per_query


def test_overrides_keep_the_other_defaults_and_the_kinds():
    params = MotionParams.from_mapping({"max_checks_per_query": 900, "path_margin_m": 1})
    assert params.max_checks_per_query == 900 and params.path_margin_m == 1.0
    assert isinstance(params.path_margin_m, float)
    assert params.certify_max_steps == DEFAULT.certify_max_steps
    with pytest.raises(AttributeError):
        params.max_checks_per_query = 2


@pytest.mark.parametrize("overrides, message", [
    ({"max_check": 10}, r"unknown motion parameters \['max_check'\]"),
    ({"max_checks_per_query": 1.5}, "max_checks_per_query: expected an integer"),
    ({"max_checks_per_query": 0}, "max_checks_per_query: expected an integer >= 1"),
    ({"path_margin_m": "wide"}, "path_margin_m: expected a number"),
    ({"certify_eps_m": float("nan")}, "certify_eps_m: expected a finite number"),
    ({"range_min_rad": 0.6}, "range_min_rad: expected at most range_max_rad"),
    ({"margin_check_fraction": 2.0}, "margin_check_fraction: expected a fraction <= 1"),
    ({"simplify_passes": True}, "simplify_passes: expected an integer"),
])
def test_bad_overrides_name_the_parameter(overrides, message):
    with pytest.raises(OptionError, match=message):
        MotionParams.from_mapping(overrides)


def test_yaml_overrides_name_the_file(tmp_path):
    path = tmp_path / "motion.yaml"
    path.write_text("max_checks_per_query: 1234\n")
    assert MotionParams.from_yaml(path).max_checks_per_query == 1234
    path.write_text("ik_near_rad: [1, 2]\n")
    with pytest.raises(OptionError, match="motion.yaml: ik_near_rad: expected a number"):
        MotionParams.from_yaml(path)


@pytest.fixture(scope="module")
def around_the_wall_for_params(scene):
    """Grasp points left and right of the scene's wall: no straight path between them."""
    ends = [scene.ik(scene.checker()).solve(Pose(p, scene.down), collision_free=True)
            for p in ((0.5, 0.25, 0.45), (0.5, -0.25, 0.45))]
    assert all(q is not None for q in ends), "test set-up: both points should be reachable and free"
    return ends


def test_a_planner_spends_the_budget_its_params_give(scene, around_the_wall_for_params):
    checker = scene.checker()
    params = MotionParams(max_checks_per_query=300)
    result = ArmMotionPlanner(checker, try_direct=False, seed=1, params=params).plan(*around_the_wall_for_params)
    assert result.status is MotionStatus.BUDGET_EXHAUSTED and not result.solved
    assert 300 <= result.validity_checks <= 300 + 10
