"""The front door: a scene goes in, a goal is posted, an executed and checked plan comes out.

``Engine`` wires the layers of DESIGN.md together: ``sim.SimWorld`` (the robot and its
world), ``kb.KnowledgeBase`` (a-priori knowledge from the scene, perception events as
they come), ``planners.TaskManager`` (goals, plans, replanning) and
``tmi.TaskMotionExecutor`` (goal poses, OMPL motions, failure causes). Item poses are
never handed to the KB: the robot perceives them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Sequence

from core.detections import UNKNOWN_CLASS
from core.errors import DomainError, KnowplanError, PlanNotFound, shown
from knowplan import shared_world
from planners.actions import Action, Outcome
from planners.manager import GoalReport, TaskManager
from planners.task import TaskPlanner
from sim import FaultConfig, Scene, SimWorld, load_scene
from sim.perception import Perception
from tmi.params import TmiParams

from knowplan.assembly import class_sizes, fault_config, knowledge_from_scene, tmi_for_world, tmi_params_from
from knowplan.options import check_detector, check_engine_options, check_path
from knowplan.skills_wiring import skill_runner_for
from knowplan.power import wire_power
from knowplan.report import ActionRecord, ExecutionReport, FailureRecord
from knowplan.report.files import check_report_path, check_snapshot_dir

DOMAIN_OF_ROBOT = {"mobile_panda": "fulfillment", "fixed_panda": "tabletop"}


class Engine:
    """One robot in one scene, serving goals.

    Parameters
    ----------
    scene: a scene name under ``domains/scenes/``, a path to a scene file, or a ``sim.Scene``.
    planner: unified-planning engine name; motion: OMPL planner name.
    mode: "offline" (plan the goal, replan on failure) or "online" (replan after each action).
    seed: seeds the simulator, perception noise, faults and the motion planner.
    faults: ``sim.FaultConfig`` or a dict of its fields (grasp slip, pose noise, base slip, ...).
    report_path: stream the execution report there (JSON Lines) while the run goes.
    snapshots: save a PNG of the scene after each action into this folder.
    on_action: called with each ``ActionRecord`` as soon as the action has run.
    tmi_params: the TMI's tunables and work budgets: a ``TmiParams``, a dict of overrides
        of its defaults, or a YAML file of them (per scene or robot).
    detector: "oracle" (the simulator's segmentation names each detection) or "svm" (the
        shape classifier names its class, the KB's beliefs its instance; seed 001);
        classifier: the model file for "svm" (default the shipped one).
    store: the shared world-model store (``kb.store``: a directory or an http:// SPARQL
        endpoint) this Engine mirrors its KB into and resumes from (``knowplan.shared_world``).

    Raises, before the world is built (``knowplan.options``): ``OptionError`` for a bad
    option (seed not an integer in 0..2**32-1, mode, gui, ...), ``BackendError`` for an
    unknown planner or motion name (listing the known ones), ``FaultConfigError`` /
    ``TmiParamsError`` naming the field, ``ReportError`` for a report or snapshot path
    that cannot be written; then ``SceneError`` for a missing or malformed scene;
    ``StoreUnavailable`` / ``StoreMismatch`` for a store that does not answer or does not fit.
    """

    def __init__(self, scene: str | Path = "grocery", *, planner: str = "fast-downward", motion: str = "RRTConnect",
                 mode: str = "offline", seed: int = 0, faults: FaultConfig | dict | None = None, gui: bool = False,
                 report_path: str | Path | None = None, snapshots: str | Path | None = None,
                 on_action: Callable[[ActionRecord], None] | None = None,
                 tmi_params: TmiParams | dict | str | Path | None = None, detector: str = "oracle",
                 classifier: str | Path | None = None, store: str | Path | None = None):
        # every option is checked before the world is built (seconds): a bad one fails at once
        self.seed = check_engine_options(scene=scene, planner=planner, motion=motion, mode=mode, seed=seed,
                                         gui=gui, on_action=on_action)
        check_detector(detector)
        chosen_faults, params = fault_config(faults, self.seed), tmi_params_from(tmi_params)
        self.report_path = check_report_path(path) if (path := check_path(report_path, "report_path")) else None
        self.snapshots = check_snapshot_dir(path) if (path := check_path(snapshots, "snapshots")) else None
        self.scene = scene if isinstance(scene, Scene) else load_scene(scene)
        # the shared store (kb.store) answers before anything is built on it, or the Engine does not start
        self.store = shared_world.open_store(store) if store is not None else None
        self.world = SimWorld(self.scene, gui=gui, seed=self.seed, faults=chosen_faults)
        self.kb = None
        try:
            self.kb = knowledge_from_scene(self.scene, self.world.robot, required_roles=("home",))
            self.perception = Perception(self.world, seed=self.seed, known_sizes=class_sizes(self.scene),
                                         detector=detector, beliefs=self.kb,
                                         classifier=check_path(classifier, "classifier"))
            shapes = {item.id: item.shape for item in self.scene.items}
            skills = skill_runner_for(scene, self.scene, self.world)    # a learned skill's policy file, if any
            self.tmi = tmi_for_world(self.world, self.kb, self.perception, motion=motion, seed=self.seed,
                                     shape_of=shapes.get, params=params, skills=skills)
            self.domain = DOMAIN_OF_ROBOT.get(self.scene.robot.model, "fulfillment")
            self.manager = TaskManager(self.kb, _Recorder(self), planner=TaskPlanner(self.domain, engine=planner),
                                       mode=mode, robot=self.scene.robot.id, grip_problem=self.tmi.grip_problem,
                                       max_uncover=params.max_hider_removals)
        except BaseException:
            if self.store is not None:
                self.store.close()
            if self.kb is not None:
                self.kb.close()
            self.world.close()
            raise
        self.report = ExecutionReport(scene=self.scene.name, seed=self.seed)
        self._posted: list[str] = []
        self._requested: set[int] = set()  # seqs of the goals posted through this Engine
        self.on_action = on_action
        self.action_hooks: list[Callable[[ActionRecord], None]] = []
        # called with each Action just before it runs (the web front end speaks its annotation)
        self.before_action_hooks: list[Callable[[Action], None]] = []
        self.power = wire_power(self)  # battery and docks (knowplan.power); None when the scene has neither
        if self.store is not None:
            shared_world.link_or_close(self)

    # -- goals ---------------------------------------------------------------------------
    def post_goal(self, goal: str, priority: int | None = None, *, kind: str = "order", name: str = ""):
        """Queue a PDDL goal over KB individuals, e.g. ``"(on coffee_can_1 counter_1)"``.

        ``priority``: a non-negative integer, higher first (orders 10, restocking 1).
        Raises DomainError for a goal that is not a formula string, malformed, names unknown
        objects or objects of the wrong type; OptionError for a bad priority. A goal no state
        satisfies (an item on two places) is queued and fails UNSOLVABLE before any action.
        """
        if self.store is not None:
            shared_world.claim_items(self, goal)  # ItemClaimed when another robot has one of them
        queued = self.manager.post_goal(goal, priority, kind=kind, name=name)
        self.note_requested(queued)
        return queued

    @property
    def home(self) -> str:
        """The furniture with the role ``home``: where orders go and the robot returns."""
        return self.manager.home

    def order(self, item_class: str, *, to: str | None = None, priority: int | None = None):
        """Order an item of ``item_class`` (an ontology class) delivered to ``to``."""
        options = {} if priority is None else {"priority": priority}
        queued = self.manager.order(item_class, to=to, **options)
        self.note_requested(queued)
        return queued

    def hand_over(self, item: str) -> None:
        """A customer takes ``item`` from the home place: it leaves the simulated world and
        the KB (a later order of its class takes another instance, or finds none left).
        DomainError if the KB does not believe it is on the home place or a goal wants it."""
        if not isinstance(item, str) or not self.kb.holds("on_physical", item, self.home):
            raise DomainError(f"hand_over: {shown(item)} is not on {self.home} (only a delivered item can be taken)")
        if item in self.manager.wanted_items():
            raise DomainError(f"hand_over: a queued goal still wants {item}")
        self.world.remove_object(item)
        self.kb.remove_item(item)

    def command(self, text: str, *, user=None, bank=None, on_step=None):
        """Serve a spoken command ("please bring me a coffee can"): classified by its verb,
        test actions retrieved from the Test Action Bank, nouns grounded in the KB, then acted
        on (``knowplan.commands``). ``user``: a ``tab.SimulatedUser`` who answers test actions
        when the command is ambiguous; ``bank``: a ``tab.TestActionBank`` (default: the
        default bank file); ``on_step``: called with each step's record as it happens.
        Returns a ``CommandResult``; ``self.report`` has every step as a ``command`` record."""
        from knowplan.commands import run_command
        return run_command(self, text, user=user, bank=bank, on_step=on_step)

    def note_requested(self, goal) -> None:
        """Count ``goal`` (a ``planners.goals.Goal`` queued on ``self.manager``) as the user's:
        the run's ``success`` and status are about these goals, and the next ``run`` is
        titled with their formulas. ``post_goal`` and ``order`` do it for their goals."""
        self._posted.append(goal.formula)
        self._requested.add(goal.seq)

    def _is_requested(self, goal) -> bool:
        """Posted by the user, or anything but restocking (only the Task Manager posts goals
        on its own, and those are of kind "replenish")."""
        return goal.seq in self._requested or goal.kind != "replenish"

    def survey(self) -> None:
        """Drive to each furniture and look at each of its levels, telling the KB what is seen.

        This is how ``knowplan query`` learns item poses: the robot perceives them (the
        scene's item poses are never handed to the KB).
        """
        robot = self.scene.robot.id
        for furniture in self.scene.furniture:
            if furniture.kind == "Basket" and self.domain == "fulfillment":
                continue
            here = (self.kb.ask("robot_at", robot, "F") or [{"F": robot}])[0]["F"]
            if here != furniture.id and self.world.robot.base_joints:
                self.tmi.execute(Action("MoveBase", (robot, here, furniture.id)))
            info = self.kb.furniture_info(furniture.id)
            x, y, _ = info["pose"].position
            for level in info["levels"]:
                for detection in self.perception.perceive((x, y, level + 0.05)):
                    if detection.cls == UNKNOWN_CLASS:   # not classified: nothing to tell the KB
                        continue
                    self.kb.perceive(detection.id, detection.cls, detection.pose, detection.size,
                                     detection.confidence, detection.time)

    def current_plan(self) -> tuple[list[Outcome], list[Action]]:
        """The running goal's outcomes so far and the actions its current plan has left
        (both empty when no goal runs). Read it between actions, from the thread that runs."""
        running = self.manager.current
        if running is None:
            return [], []
        return list(running.report.outcomes), list(running.remaining or [])

    # -- running -------------------------------------------------------------------------
    def run(self, until_idle: bool = True) -> ExecutionReport:
        """Serve the queued goals (and, with ``until_idle``, due replenishment) to the end.

        Each call returns a new report (``self.report``) covering that run only. Its
        ``success`` says whether the goals posted through ``post_goal``/``order`` were
        achieved; restocking the manager posted on its own is reported apart (extra goals).
        Whatever error ends the run, the report still gets its summary record (status
        INTERRUPTED or ABORTED, naming the error), then the error propagates. A report file
        that cannot be written raises ``ReportError`` before the first action (the goals stay
        queued); one that fails mid-run raises it after the action whose record failed.
        """
        self.start_run(" ".join(self._posted))
        goal_reports, status, message = self.serve_queue(until_idle=until_idle)
        if status == "SUCCESS":
            status, message = self._requested_status(goal_reports)
        return self.finish_run(status, message)

    # -- a run in steps (``run`` is start_run, serve_queue, finish_run): a spoken command serves
    # several goals (its test actions, then the accepted goal) into one report (knowplan.commands)
    def start_run(self, title: str) -> ExecutionReport:
        """Begin a run: ``self.report`` becomes a new report titled ``title`` (its ``goal``), saved
        to ``report_path`` at once so that later records stream there; goals noted before no longer
        title the next ``run``. ReportError, before any action, if the file cannot be written."""
        self.report = ExecutionReport(goal=title, scene=self.scene.name, seed=self.seed)
        if self.report_path:
            self.report.save(self.report_path)
        self._posted = []
        return self.report

    def serve_queue(self, *, until_idle: bool) -> tuple[list[GoalReport], str, str]:
        """Serve the queued goals into the open report, one goal record each, and return
        ``(goal reports of this call, status, message)``. Status is PLAN_NOT_FOUND (message:
        why) when planning failed, else SUCCESS: whether the goals were achieved is in their
        reports. ``until_idle`` also serves the restocking the idle manager posts. Any other
        error closes the report as ``abort_run`` does and propagates."""
        first = len(self.manager.reports)  # the manager's reports before this run are not this run's
        status, message = "SUCCESS", ""
        try:
            goal_reports = self.manager.run(until_idle=until_idle)
        except PlanNotFound as error:
            goal_reports, status, message = self.manager.reports[first:], "PLAN_NOT_FOUND", str(error)
        except BaseException as error:
            self.abort_run(error, self.manager.reports[first:])
            raise
        for goal_report in goal_reports:
            self._record_goal(goal_report)
        if self.store is not None:
            shared_world.release_items(self, goal_reports)  # ended goals' items: free for other robots
        return goal_reports, status, message

    def finish_run(self, status: str, message: str = "") -> ExecutionReport:
        """End the run: the report's summary record with ``status`` (the run succeeded when it
        is "SUCCESS"), ``message`` and the KB's final state. Returns ``self.report``."""
        self.report.finish(success=status == "SUCCESS", status=status, message=message,
                           final_state=self._final_state())
        return self.report

    def _requested_status(self, goal_reports: list[GoalReport]) -> tuple[str, str]:
        """SUCCESS when every requested goal was achieved; else the first failed one's
        status and why each failed. A requested goal still queued (the manager ran out of
        steps) is not achieved either."""
        failed = [g for g in goal_reports if self._is_requested(g.goal) and not g.success]
        unfinished = [e.goal for e in self.manager.queue + [self.manager.current]
                      if e is not None and self._is_requested(e.goal)]
        if not failed and not unfinished:
            return "SUCCESS", ""
        message = "; ".join([f"{g.goal.formula}: {g.reason or g.status.value}" for g in failed]
                            + [f"{goal.formula}: not finished" for goal in unfinished])
        return (failed[0].status.name if failed else "UNFINISHED"), message

    def abort_run(self, error: BaseException, finished: Sequence[GoalReport] = ()) -> ExecutionReport:
        """End a run that ``error`` cut short: a goal record for each of ``finished`` (goal
        reports not yet recorded) and for the goal that was running, then the summary record,
        status INTERRUPTED for a KeyboardInterrupt, else ABORTED, naming the error. The caller
        re-raises ``error``. Returns ``self.report``."""
        if isinstance(error, KeyboardInterrupt):
            status, message = "INTERRUPTED", "interrupted by the user"
        else:
            status, message = "ABORTED", f"{type(error).__name__}: {error}"
        for goal_report in finished:
            self._record_goal(goal_report)
        if self.manager.current is not None:
            self._record_goal(self.manager.current.report, status=status, reason=message)
        try:
            final_state = self._final_state()
        except Exception as failure:  # the error may have left the KB unreadable: still write the summary
            final_state = {"error": f"{type(failure).__name__}: {failure}"}
        self.report.finish(success=False, status=status, message=message, final_state=final_state)
        return self.report

    def _record_goal(self, goal_report: GoalReport, *, status: str | None = None, reason: str | None = None) -> None:
        """One goal record; ``status``/``reason`` override the manager's for a goal an error cut short."""
        goal = goal_report.goal
        self.report.add_goal({
            "formula": goal.formula, "name": goal.name, "kind": goal.kind, "priority": goal.priority,
            "requested": self._is_requested(goal), "status": status or goal_report.status.name,
            "reason": goal_report.reason if reason is None else reason, "replans": goal_report.replans,
            "preempted": goal_report.preempted, "actions": [str(a) for a in goal_report.actions],
        })
        self.report.add_time("kb", goal_report.timings.get("kb", 0.0))
        self.report.add_time("task", goal_report.timings.get("task", 0.0))

    def _final_state(self) -> dict[str, Any]:
        try:
            return {**self.kb.snapshot(), **shared_world.store_state(self.store)}
        except KnowplanError as error:
            return {"error": str(error)}

    def _after_action(self, outcome: Outcome) -> ActionRecord:
        goal = self.manager.current.goal.formula if self.manager.current else ""
        record = ActionRecord.from_outcome(len(self.report.actions), goal, outcome)
        self.report.add_action(record)
        for component in ("tmi", "motion", "execution", "perception"):
            self.report.add_time(component, outcome.timings.get(component, 0.0))
        if not outcome.success:
            self.report.add_failure(FailureRecord(record.index, goal, record.action, record.cause, record.objects,
                                                  record.message, replan=len(self.report.replans)))
            self.report.add_replan({"after_action": record.index, "goal": goal, "cause": record.cause,
                                    "objects": record.objects})
        if self.snapshots:
            self.world.snapshot(self.snapshots / f"{record.index:03d}_{record.name}.png")
        if self.on_action:
            self.on_action(record)
        for hook in list(self.action_hooks):
            hook(record)
        return record

    # -- lifetime ------------------------------------------------------------------------
    # -- learned tasks (learn/, seed 003; knowplan/learning.py) ---------------------------
    def learn(self, name: str, demonstrations, *, min_support: int | None = None, recognisers=None,
              on_demo=None, save: bool = True):
        """Learn ``name`` from (before, after) scene files, tell this KB (``learned_task/1``,
        ``learned_rule/6``) and, with ``save``, write it to ``knowplan.learning.task_file(name)``."""
        from knowplan.learning import learn_from_scenes, remember, save_task
        task = learn_from_scenes(name, demonstrations, min_support=min_support, recognisers=recognisers,
                                 on_demo=on_demo, seed=self.seed)
        remember(self.kb, task)
        if save:
            save_task(task)
        return task

    def do(self, task):
        """Ground a learned task (a ``learn.LearnedTask`` or its name: from this KB, else its file)
        in this scene, plan and execute its goal, and check the rules by looking again."""
        from knowplan.learning import do_task, find_task
        return do_task(self, task if hasattr(task, "rules") else find_task(task, self.kb))

    def close(self) -> None:
        self.report.close()
        if self.store is not None:
            self.store.close()
        self.kb.close()
        self.world.close()

    def __enter__(self) -> "Engine":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class _Recorder:
    """The executor the Task Manager sees: the TMI, with every outcome reported live."""

    def __init__(self, engine: Engine):
        self.engine = engine

    def execute(self, action: Action) -> Outcome:
        for hook in list(self.engine.before_action_hooks):
            hook(action)
        outcome = self.engine.tmi.execute(action)
        self.engine._after_action(outcome)
        return outcome


def plan_and_execute(goal: str, scene: str | Path = "grocery", *, planner: str = "fast-downward",
                     motion: str = "RRTConnect", mode: str = "offline", seed: int = 0,
                     faults: FaultConfig | dict | None = None, gui: bool = False,
                     report_path: str | Path | None = None, snapshots: str | Path | None = None) -> ExecutionReport:
    """Plan and execute one PDDL goal in a scene; returns the ``ExecutionReport``.

    >>> report = plan_and_execute("(on coffee_can_1 counter_1)", scene="grocery")  # doctest: +SKIP
    >>> report.success, [a.action for a in report.actions]                        # doctest: +SKIP
    """
    with Engine(scene, planner=planner, motion=motion, mode=mode, seed=seed, faults=faults, gui=gui,
                report_path=report_path, snapshots=snapshots) as engine:
        engine.post_goal(goal)
        return engine.run(until_idle=False)
