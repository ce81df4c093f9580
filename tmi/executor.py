"""The Task-Motion Interface executor: one symbolic action in, an ``Outcome`` out.

``TaskMotionExecutor.execute(action)`` follows the paper's Figure 8: the action library
(``tmi/actions.yaml``) names the handler of each action and splits it into steps; the
handler (``tmi.actions.*``) computes goal poses from the KB's beliefs, plans every
motion of a try before anything moves, varies the approach yaw when planning fails, and
explains a failure as a ``Cause`` the task planner acts on. Execution results (gripper
joint values, perception) are checked and written back into the KB.

Poses of items are read from the KB only; the robot, its sensors and the collision
geometry come through the protocols of ``tmi.interfaces``, never a target's pose.
"""

from __future__ import annotations

import importlib
import math
import time
from typing import Callable

from core.errors import DomainError
from planners.actions import Action, Outcome

from tmi import grasps as gr
from tmi import poses as ps
from tmi.actions.base import ActionHandler
from tmi.actions.pick import PickObject
from tmi.context import ActionRun, HeldState, TmiContext, TmiMemory
from tmi.interfaces import MotionPlanning
from tmi.kbview import KbView
from tmi.library import ActionLibrary, ActionSpec, load_library
from tmi.params import TmiParams

__all__ = ["TaskMotionExecutor", "HeldState", "load_handler"]

#: the Panda's horizontal-ish reach from its shoulder (joint 2) to the grasp centre
PANDA_REACH_M = 0.855 + 0.105 - 0.107  # link lengths to the flange, plus the hand, minus the wrist offset


class TaskMotionExecutor:
    """Dispatches symbolic actions to their handlers over one shared context and memory.

    Parameters
    ----------
    kb: the knowledge base (beliefs are read from it and observations written to it);
        it must have the methods of ``tmi.kbview.REQUIRED_KB_METHODS``.
    robot: the robot (``tmi.interfaces.RobotBody``; ``sim.Robot`` fits).
    perception: ``perceive(point, frames=, only=) -> detections`` (``sim.Perception``).
    arm_executor: runs arm paths and the gripper, says what is held; also the planning
        scene (``name_of``/``body_of``) and base executor unless ``scene`` /
        ``base_executor`` are given (``sim.SimWorld`` is all three).
    motion: the motion planning (``tmi.interfaces.MotionPlanning``;
        ``motion.ArmPlanning`` over the simulator's robot fits).
    params: the tunables and work budgets (``TmiParams``).
    seed: the episode seed every motion and IK query's seed is derived from.
    clock: the time stamped on KB events (pass the simulator's clock so KB events and
        detections share one time line; default ``time.time``).
    shape_of: item id -> ``"box"`` or ``"cylinder"`` (the a-priori shape).
    skills: the runner of learned skills (``tmi.interfaces.SkillRunner``) the ShakeOut
        handler uses; None: no learned skill is available (ShakeOut fails, saying so).

    Raises
    ------
    BackendError: the KB lacks a method the TMI needs.
    DomainError: a library entry names a handler that cannot be loaded.
    """

    def __init__(self, kb, robot, perception, arm_executor, *, motion: MotionPlanning, base_executor=None,
                 scene=None, params: TmiParams | None = None, seed: int = 0, library: ActionLibrary | None = None,
                 gripper: gr.GripperModel | None = None, base_model: ps.BasePoseModel | None = None,
                 clock: Callable[[], float] | None = None, shape_of: Callable[[str], str] | None = None,
                 max_reach: float = PANDA_REACH_M, skills=None):
        library = library or load_library()
        self.ctx = TmiContext(
            kb=KbView(kb), robot=robot, perception=perception, arm_executor=arm_executor,
            base_executor=base_executor or arm_executor, scene=scene or arm_executor, motion=motion,
            library=library, clock=clock or time.time, params=params or TmiParams(),
            gripper=gripper or gr.GripperModel(max_opening=float(robot.max_opening)),
            base_model=base_model or ps.BasePoseModel(arm_offset=_arm_offset(robot, motion),
                                                      robot_radius=float(robot.radius)),
            shape_of=shape_of or (lambda item: "box"), max_reach=float(max_reach), seed=int(seed),
            skills=skills,
        )
        self.memory = TmiMemory()
        self._handlers = {name: load_handler(library[name])(self.ctx, self.memory) for name in library.names()}

    @property
    def kb(self):
        return self.ctx.kb.kb

    @property
    def params(self) -> TmiParams:
        return self.ctx.params

    @property
    def held(self) -> HeldState | None:
        """What the TMI believes the hand holds."""
        return self.memory.held

    def execute(self, action: Action) -> Outcome:
        """Run one symbolic action; every outcome carries motions, tries, checks, timings, cause.

        Raises ``DomainError`` for an action the library does not know or whose
        arguments do not fit its parameters.
        """
        spec = self.ctx.library[action.name]
        args = spec.bind(action.args)
        return self._handlers[action.name].perform(spec, args, self._new_run(action))

    def grip_problem(self, item: str) -> str | None:
        """Why the gripper cannot hold ``item`` from any side (its known size), or None.

        The Task Manager asks this before planning, so an item too wide is planned around
        (never relocated, never tried) instead of failing NO_GRASP at every replan.
        """
        size = self.ctx.kb.a_priori_size(item)  # perceived sizes carry noise
        if size is None:
            return None
        width, gripper = min(size[:2]), self.ctx.gripper
        if gripper.fits(width):
            return None
        return (f"{item} is too wide for the gripper: {width:.3f} m, it closes on {gripper.min_opening:.3f}.."
                f"{gripper.max_opening - 2 * gripper.margin:.3f} m")

    def plan_pick(self, item: str, place: str = "") -> tuple[Outcome, dict | None]:
        """Plan (do not execute) a pick of ``item``: the outcome of planning and the motions.

        The benchmark of Table 3 measures exactly this: whether TMI and AM find grasp
        poses and collision-free motions, with how many tries and how much planning time.
        """
        spec = self.ctx.library["PickObject"]
        run = self._new_run(Action("PickObject", (self.ctx.robot.id, item, place)))
        handler = self._handlers["PickObject"]
        if not isinstance(handler, PickObject):
            raise DomainError(f"plan_pick: the library's PickObject handler {spec.handler} is not a PickObject")
        plan = handler.plan(spec, item, place, run)
        if isinstance(plan, Outcome):
            return plan, None
        attempt = plan[-1]
        return run.ok(f"planned {item} at yaw {math.degrees(attempt.yaw):.0f} deg"), {
            "grasp": plan[3], "yaw": attempt.yaw, "plans": attempt.plans, "goals": attempt.goals,
        }

    def _new_run(self, action: Action) -> ActionRun:
        run = ActionRun(action, index=self.memory.actions_run, seed=self.ctx.seed, params=self.ctx.params)
        self.memory.actions_run += 1
        return run


def load_handler(spec: ActionSpec) -> type[ActionHandler]:
    """The handler class a library entry names (``module:Class``), imported on first use."""
    module_name, _, class_name = spec.handler.partition(":")
    try:
        handler = getattr(importlib.import_module(module_name), class_name)
    except (ImportError, AttributeError) as error:
        raise DomainError(f"action {spec.name}: handler {spec.handler!r} cannot be loaded ({error})") from None
    if not (isinstance(handler, type) and issubclass(handler, ActionHandler)):
        raise DomainError(f"action {spec.name}: handler {spec.handler!r} is not a tmi.actions.base.ActionHandler")
    return handler


def _arm_offset(robot, motion: MotionPlanning) -> tuple[float, float]:
    """Where the arm's shoulder sits in the base frame (for base pose computation)."""
    local = robot.base_pose().inverse().transform_point(motion.shoulder())
    return (float(local[0]), float(local[1]))
