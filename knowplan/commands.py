"""Spoken commands to goals, as the Test Action Bank thesis does it (seed 000, chapters 3-5).

``Engine.command("please bring me a coffee can")``:

1. the verb-based task classifier gives the task category (pass, move, feed, support) and
   the clues (nouns, adjectives, adverbs) of the command (``tab.classify``);
2. the Test Action Bank retrieves the task and its test actions backward from the most
   specific task matching the clues (``tab.bank``);
3. the clue nouns are grounded in the KB to item instances (``tab.ground``);
4. one class of item meant: it is ordered to the place the command names (the home counter
   by default). Several classes meant (``bring me a can``): the robot performs the retrieved
   test actions on a candidate (takes it up, holds it toward the user), the user accepts or
   rejects it (``tab.simulated_user``), a rejected candidate goes back where it came from and
   the next is shown; the accepted one is delivered.

How this robot performs each test action is data (``domains/pddl/<domain>/test_actions.yaml``):
a PDDL goal the Task Manager plans and the TMI executes like any other. Every step goes into
the run's execution report as a ``command`` record.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable

import yaml

from core.errors import DomainError, KnowplanError, shown
from core.paths import REPO_ROOT
from tab.simulated_user import SimulatedUser, UserResponse

if TYPE_CHECKING:
    from knowplan.engine import Engine
    from knowplan.report import ExecutionReport

UNRESOLVED = "UNRESOLVED"  # the run's status when the command never became a goal


@dataclass(frozen=True)
class TestActionGoals:
    """How one robot domain performs test actions (``test_actions.yaml``)."""

    probe: dict[str, str]
    deliver: dict[str, str]
    on_reject: str
    max_candidates: int

    @staticmethod
    def of_domain(domain: str) -> "TestActionGoals":
        path = REPO_ROOT / "domains" / "pddl" / domain / "test_actions.yaml"
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
            actions = data["test_actions"]
            probe = {_key(name): spec["goal"] for name, spec in actions.items() if spec["phase"] == "probe"}
            deliver = {_key(name): spec["goal"] for name, spec in actions.items() if spec["phase"] == "deliver"}
            return TestActionGoals(probe, deliver, data["on_reject"], int(data["max_candidates"]))
        except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError, AttributeError) as error:
            raise DomainError(f"{path}: expected test_actions (name: {{phase: probe|deliver, goal: ...}}), "
                              f"on_reject and max_candidates: {type(error).__name__}: {error}") from None

    def performable(self, test_actions: list[str]) -> list[str]:
        return [a for a in test_actions if _key(a) in self.probe or _key(a) in self.deliver]


@dataclass
class CommandResult:
    """What became of a spoken command; ``report`` holds every step as ``command`` records."""

    text: str
    status: str
    reason: str = ""
    classification: Any = None
    retrieval: Any = None
    grounding: Any = None
    goal: str | None = None
    responses: list[UserResponse] = field(default_factory=list)
    report: "ExecutionReport | None" = None
    questions: int = 0  # questions the robot asked back (tab.dialogue)

    @property
    def success(self) -> bool:
        return self.status == "SUCCESS"


class _CommandRun:
    """One command served into one report: each step is recorded as it happens."""

    def __init__(self, engine: "Engine", text: str, user: SimulatedUser | None, bank: Any,
                 on_step: Callable[[dict[str, Any]], None] | None = None):
        self.engine, self.text, self.user, self.bank, self.on_step = engine, text, user, bank, on_step
        self.goals = TestActionGoals.of_domain(engine.domain)
        self.result = CommandResult(text, UNRESOLVED)

    def record(self, step: str, **fields: Any) -> None:
        record = {"step": step, **fields}
        self.engine.report.add_command(record)
        if self.on_step:
            self.on_step(record)

    def run(self) -> CommandResult:
        from tab.classify import classify
        from tab.ground import ground

        self.record("heard", text=self.text)
        classification = self.result.classification = classify(self.text)
        self.record("classified", **_classification_fields(classification))
        if classification.category == "unclassified":
            return self.unresolved(f"not a task: {classification.reason}")
        retrieval = self.result.retrieval = self.bank.retrieve(classification.category, _clue_words(classification))
        self.record("retrieved", task=retrieval.task, path=list(retrieval.path),
                    test_actions=list(retrieval.test_actions))
        if not self.goals.performable(list(retrieval.test_actions)):
            return self.unresolved(f"this robot cannot perform the test actions of {retrieval.task!r}: "
                                   f"{', '.join(retrieval.test_actions) or 'none retrieved'}")
        grounding = self.result.grounding = ground(classification, self.engine.kb)
        classes = _candidate_classes(grounding, self.engine.kb)
        self.record("grounded", candidates=[c.instance for c in grounding.candidates], classes=classes,
                    target=grounding.place, reason=grounding.reason)
        if not classes:
            return self.unresolved(f"nothing in the store is meant: {grounding.reason}{self.nearest(grounding)}")
        if grounding.place is None:
            return self.unresolved(grounding.place_why)
        if len(classes) == 1:
            return self.deliver_class(classes[0], grounding.place)
        if callable(getattr(self.user, "answer", None)):
            return self.ask_back(classes, grounding.place)
        return self.ask_user(classes, grounding.place, list(retrieval.test_actions))

    # -- asking back (tab.dialogue) ------------------------------------------------------
    def say(self, text: str) -> None:
        """A sentence the robot says (spoken by the page's speech path, printed by the CLI)."""
        self.record("say", text=text)

    def nearest(self, grounding: Any) -> str:
        """What the store has of the nearest kind to an unknown noun, said and returned as a clause."""
        from tab.dialogue import nearest_kinds
        from tab.ground import words_of

        if not grounding.unknown_nouns:
            return ""
        kb = self.engine.kb
        labels = {kb.class_of(i): words_of(kb.class_of(i)) for i in kb.individuals("Item")}
        noun = grounding.unknown_nouns[0]
        kinds = nearest_kinds(noun, labels)
        if not kinds:
            return ""
        listed = _listed([f"the {labels[c]}" for c in kinds])
        self.say(f"There is no {noun} here. Of the nearest kind the store has {listed}.")
        return f"; of the nearest kind the store has {', '.join(kinds)}"

    def ask_back(self, classes: list[str], target: str) -> CommandResult:
        """Ask which class is meant; re-ask an answer that fits none at most ``max_reasks`` times."""
        from tab.dialogue import Option, dialogue_params, question, resolve

        options = [Option(cls, _words(cls), self.colour_of(cls, target)) for cls in classes]
        asked, why = question(options), ""
        for attempt in range(1 + dialogue_params().max_reasks):
            self.result.questions += 1
            self.record("question", text=asked, options=[o.cls for o in options], attempt=attempt + 1)
            self.say(asked)
            answer = self.user.answer(asked, options)
            index, why = resolve(answer, options)
            self.record("answer", text=answer if isinstance(answer, str) else shown(answer),
                        chosen=options[index].cls if index is not None else None, reason=why)
            if index is not None:
                return self.deliver_class(options[index].cls, target)
            asked = f"Sorry, {why}. {question(options)}"
        return self.unresolved(f"no answer fit the question after {self.result.questions} questions "
                               f"({', '.join(classes)}): {why}")

    def colour_of(self, cls: str, target: str) -> str | None:
        """The colour name of the instance of ``cls`` an order would take, where the scene gives one."""
        from tab.dialogue import colour_name

        try:
            item = self.engine.manager.free_instance(cls, target)
        except KnowplanError:
            return None
        rgb = next((getattr(i, "colour", None) for i in self.engine.scene.items if i.id == item), None)
        return colour_name(rgb)

    # -- the outcomes -------------------------------------------------------------------
    def unresolved(self, reason: str) -> CommandResult:
        self.record("unresolved", reason=reason)
        self.result.status, self.result.reason = UNRESOLVED, reason
        return self.result

    def deliver_class(self, cls: str, target: str) -> CommandResult:
        goal = self.engine.manager.order(cls, to=target)
        return self.finish_with(self.serve(goal.formula, posted=goal))

    def finish_with(self, served: tuple[str, str, str]) -> CommandResult:
        formula, status, reason = served
        self.record("goal", goal=formula, status=status, reason=reason)
        self.result.goal = formula
        self.result.status = "SUCCESS" if status == "ACHIEVED" else status
        self.result.reason = reason
        return self.result

    def ask_user(self, classes: list[str], target: str, test_actions: list[str]) -> CommandResult:
        """Show one candidate of each class in turn until the user accepts one."""
        if self.user is None:
            return self.unresolved(f"ambiguous: {', '.join(classes)} are all meant and no user is there to ask")
        probes = [a for a in test_actions if _key(a) in self.goals.probe]
        for cls in classes[: self.goals.max_candidates]:
            item = self.engine.manager.free_instance(cls, target)
            if not self.show(item, target, probes):
                continue
            response = self.user.respond(item, lambda i: self.engine.kb.ontology.ancestors(self.engine.kb.class_of(i)))
            self.result.responses.append(response)
            self.record("response", candidate=item, accepted=response.accepted, said=response.said)
            if response.accepted:
                return self.finish_with(self.serve(self.fill(self.deliver_goal(test_actions), item, target)))
            self.put_back(item, target)
        shown_items = [r.candidate for r in self.result.responses]
        return self.unresolved(f"the user accepted none of the candidates shown ({', '.join(shown_items) or 'none'})")

    def show(self, item: str, target: str, probes: list[str]) -> bool:
        """Perform the probe test actions on ``item``; False when one of them failed."""
        for action in probes:
            formula, status, reason = self.serve(self.fill(self.goals.probe[_key(action)], item, target))
            self.record("test_action", action=action, candidate=item, goal=formula, status=status, reason=reason)
            if status != "ACHIEVED":
                return False
        return True

    def put_back(self, item: str, target: str) -> None:
        formula, status, reason = self.serve(self.fill(self.goals.on_reject, item, target))
        self.record("test_action", action="put back", candidate=item, goal=formula, status=status, reason=reason)

    def deliver_goal(self, test_actions: list[str]) -> str:
        delivering = [self.goals.deliver[_key(a)] for a in test_actions if _key(a) in self.goals.deliver]
        return delivering[0] if delivering else "(on {item} {home})"

    # -- serving one goal ----------------------------------------------------------------
    def fill(self, template: str, item: str, target: str) -> str:
        return template.format(item=item, robot=self.engine.scene.robot.id, home=target,
                               origin=self.origin_of(item))

    def origin_of(self, item: str) -> str:
        """Where ``item`` was taken up from in this run, else where the KB believes it."""
        for action in reversed(self.engine.report.actions):
            if action.name == "PickObject" and action.success and item in action.args:
                return action.args[-1]
        belief = self.engine.kb.belief(item) or {}
        return belief.get("place") or self.engine.home

    def serve(self, formula: str, posted: Any = None) -> tuple[str, str, str]:
        """Plan and execute one goal to its end: ``(formula, status, reason)``."""
        goal = posted or self.engine.manager.post_goal(formula)
        self.engine.note_requested(goal)
        goal_reports, status, message = self.engine.serve_queue(until_idle=False)
        mine = [r for r in goal_reports if r.goal.seq == goal.seq]
        if status != "SUCCESS" and not mine:
            return formula, status, message
        if not mine:
            return formula, "FAILED", "the goal was not served"
        return formula, mine[-1].status.name, mine[-1].reason


def run_command(engine: "Engine", text: str, *, user: SimulatedUser | None = None, bank: Any = None,
                on_step: Callable[[dict[str, Any]], None] | None = None) -> CommandResult:
    """Serve a spoken command on ``engine`` into one report (``engine.report``)."""
    if bank is None:
        from knowplan.tab_database import open_default_bank
        bank = open_default_bank()
    engine.start_run(text if isinstance(text, str) else shown(text))
    command = _CommandRun(engine, text, user, bank, on_step)
    try:
        result = command.run()
    except KnowplanError as error:
        result = command.unresolved(f"{type(error).__name__}: {error}")
    except BaseException as error:
        engine.abort_run(error)
        raise
    engine.finish_run(result.status, result.reason)
    result.report = engine.report
    return result


def _words(cls: str) -> str:
    from tab.ground import words_of

    return words_of(cls)


def _listed(names: list[str]) -> str:
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def _key(name: str) -> str:
    return " ".join(str(name).lower().split())


def _clue_words(classification: Any) -> list[str]:
    clues = classification.clues
    return [*clues.nouns, *clues.adjectives, *clues.adverbs]


def _classification_fields(classification: Any) -> dict[str, Any]:
    clues = classification.clues
    return {"category": classification.category, "verb": classification.verb,
            "mapped_from": getattr(classification, "mapped_from", None),
            "clues": {"nouns": list(clues.nouns), "adjectives": list(clues.adjectives), "adverbs": list(clues.adverbs)},
            "similarity": dict(classification.similarity), "reason": classification.reason,
            "ambiguous_between": list(getattr(classification, "ambiguous_between", ()) or ())}


def _candidate_classes(grounding: Any, kb: Any) -> list[str]:
    """The distinct item classes the grounding's candidates belong to, best first: several
    instances of one class are not an ambiguity (any of them is what was asked for)."""
    classes: list[str] = []
    for candidate in grounding.candidates:
        cls = kb.class_of(candidate.instance)
        if cls not in classes:
            classes.append(cls)
    return classes

