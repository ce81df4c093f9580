"""The disc a base move plans with while the arm holds an item out in a carry pose (the folded
arm could not take it): out to the hand and the item's far side, not the base's own disc. A
generated store's base, turning beside the shelf it had picked from, swung a carried box into
it, twice, and the order ended "the base cannot reach" its home. Real simulator and IK on
``grocery.yaml``."""

from __future__ import annotations

import numpy as np
import pytest

from core.geometry import Pose
from knowplan.engine import Engine
from tmi.actions import steps as st
from tmi.actions.move_base import base_planner, carried_radius
from tmi.context import ActionRun, HeldState
from planners.actions import Action

SIZE = (0.125, 0.06, 0.146)


@pytest.fixture(scope="module")
def engine():
    engine = Engine("grocery")
    yield engine
    engine.close()


def _held(ctx) -> HeldState:
    item_from_ee = Pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    return HeldState(item="cookie_box_1", ee_from_item=item_from_ee, size=SIZE, shape="box",
                     picked_at=ctx.robot.ee_pose())


def test_folded_or_empty_the_base_plans_with_its_own_disc(engine):
    ctx, memory = engine.tmi.ctx, engine.tmi.memory
    assert st.at_ready(ctx, st.arm_q(ctx))
    assert carried_radius(ctx, memory) == ctx.robot.radius
    memory.held = _held(ctx)
    try:
        assert carried_radius(ctx, memory) == ctx.robot.radius
    finally:
        memory.held = None


def test_an_item_held_out_in_a_carry_pose_widens_the_disc(engine):
    ctx, memory = engine.tmi.ctx, engine.tmi.memory
    ready = np.asarray(ctx.robot.arm_configuration(), float)
    base = ctx.robot.base_pose()
    out = base.transform_point(ctx.params.carry_points_m[-1])  # 0.5 m ahead of the base centre
    goal = Pose(tuple(float(v) for v in out), st.hand_forward(base, 0.0))
    answer = ctx.motion.ik(goal, ctx.motion.checker(), seeds=[ready])
    assert answer.q is not None
    ctx.robot.set_arm_configuration(answer.q)
    memory.held = _held(ctx)
    try:
        radius = carried_radius(ctx, memory)
        assert radius >= 0.5 + 0.5 * np.hypot(*SIZE[:2]) - 0.01 > ctx.robot.radius
        run = ActionRun(Action("MoveBase", ("robot_1", "counter_1", "display_1")), index=0, seed=0, params=ctx.params)
        assert base_planner(ctx, run, radius).robot_radius == pytest.approx(radius)
    finally:
        memory.held = None
        ctx.robot.set_arm_configuration(ready)
