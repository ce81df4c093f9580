"""A parsed domain is kept per process while its files are unchanged (a warm Ray worker
parses it once), is only read by planning, and is parsed again once a file changes."""

from __future__ import annotations

import shutil

from core.paths import PDDL_DIR
from planners.task import TaskPlanner, load_domain


def test_a_domain_is_parsed_once_until_its_file_changes(tmp_path):
    folder = tmp_path / "fulfillment"
    shutil.copytree(PDDL_DIR / "fulfillment", folder)
    path = folder / "domain.pddl"
    first = load_domain(path)
    assert load_domain(path) is first
    path.write_text(path.read_text() + "\n; edited\n")
    edited = load_domain(path)
    assert edited is not first and edited.name == first.name
    annotations = folder / "annotations.yaml"
    if annotations.exists():
        annotations.write_text(annotations.read_text() + "\n# edited\n")
        assert load_domain(path) is not edited


def test_planning_leaves_the_kept_domain_as_it_was():
    from tests.task.test_task_planner import _state

    planner = TaskPlanner("fulfillment")
    assert list(planner.domain.problem.all_objects) == []
    plan = planner.plan(_state(located=True), "(on coffee_can_1 counter_1)")
    assert plan.actions  # a real plan: the problem was built (on a clone) with the state's objects
    again = TaskPlanner("fulfillment")
    assert again.domain is planner.domain and list(again.domain.problem.all_objects) == []
