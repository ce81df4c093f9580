"""The TMI's tunables: one frozen dataclass, overridable from a mapping or YAML, checked."""

from __future__ import annotations

import dataclasses

import pytest

from core.errors import BackendError, DomainError
from knowplan.engine import Engine
from planners.actions import Action
from tmi.context import ActionRun
from tmi.executor import TaskMotionExecutor
from tmi.params import TmiParams


def test_overrides_keep_the_other_defaults_and_the_shapes():
    params = TmiParams.from_mapping({"look_frames": 5, "back_out_m": [[0.2, 0.0]], "held_margin_m": 1})
    assert params.look_frames == 5 and params.back_out_m == ((0.2, 0.0),) and params.held_margin_m == 1.0
    assert params.grasp_look_frames == TmiParams().grasp_look_frames
    with pytest.raises(dataclasses.FrozenInstanceError):
        params.look_frames = 2


@pytest.mark.parametrize(("overrides", "message"), [
    ({"look_frame": 5}, r"unknown TMI parameters \['look_frame'\]; known: "),
    ({"look_frames": 2.5}, "look_frames: expected an integer, got 2.5"),
    ({"held_margin_m": "wide"}, "held_margin_m: expected a number, got 'wide'"),
    ({"held_margin_m": -0.1}, r"held_margin_m: expected non-negative values"),
    ({"max_checks_per_action": 0}, r"max_checks_per_action: expected an integer >= 1"),
    ({"carry_points_m": 3}, r"carry_points_m: expected a list like"),
])
def test_bad_overrides_name_the_parameter(overrides, message):
    with pytest.raises(DomainError, match=message):
        TmiParams.from_mapping(overrides)


def test_yaml_overrides_name_the_file(tmp_path):
    good = tmp_path / "robot.yaml"
    good.write_text("grasp_look_frames: 2\nmax_checks_per_query: 3000\n")
    assert TmiParams.from_yaml(good).max_checks_per_query == 3000
    bad = tmp_path / "bad.yaml"
    bad.write_text("speed: fast\n")
    with pytest.raises(DomainError, match=r"bad.yaml: unknown TMI parameters \['speed'\]"):
        TmiParams.from_yaml(bad)


def test_the_engine_takes_params_per_scene_and_reports_bad_ones(tmp_path):
    overrides = tmp_path / "grocery_tmi.yaml"
    overrides.write_text("look_frames: 1\n")
    with Engine("grocery", tmi_params=overrides) as engine:
        assert engine.tmi.params.look_frames == 1
    with pytest.raises(DomainError, match="tmi_params: unknown TMI parameters"):
        Engine("grocery", tmi_params={"nonsense": 1})


def test_query_budgets_shrink_with_what_the_action_has_left():
    params = TmiParams(max_checks_per_query=5000, max_checks_per_action=12000, min_checks_per_query=300)
    run = ActionRun(Action("PickObject", ("robot_1", "x", "y")), index=3, seed=7, params=params)
    assert run.query_checks() == 5000
    run.charge(10000)
    assert run.query_checks() == 2000 and not run.exhausted()
    run.charge(2000)
    assert run.exhausted() and run.query_checks() == 300


def test_query_seeds_depend_on_the_action_and_try_not_on_work_done_before():
    params = TmiParams()
    action = Action("PickObject", ("robot_1", "x", "y"))
    first, second = (ActionRun(action, index=3, seed=7, params=params) for _ in range(2))
    second.charge(5000)  # work done does not shift the seeds
    assert [first.query_seed() for _ in range(3)] == [second.query_seed() for _ in range(3)]
    first.tries = second.tries = 1
    assert first.query_seed() == second.query_seed()
    other = ActionRun(action, index=4, seed=7, params=params)
    assert other.query_seed() != ActionRun(action, index=3, seed=7, params=params).query_seed()


def test_a_kb_without_the_methods_the_tmi_needs_is_refused():
    class HalfKb:
        def ask(self, *args):
            return []

    with pytest.raises(BackendError, match="the TMI needs the methods pose_of, size_of"):
        TaskMotionExecutor(HalfKb(), object(), None, None, motion=None)
