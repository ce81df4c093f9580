"""Grounding a learned task in a new scene: which perceived objects fill its roles.

A role's object must carry every feature type the rules name for it (a box whose top is a
``surface`` for the can's ``base``). Where the rules put one feature on another (``fits`` in
``learn/goals.yaml``), its footprint must fit within the other's: a top wider than the
bottom's surface is refused here, never tried. The rules already holding for a pair means
the task is done there. ``rules_hold`` is the check after execution: the robot looks
again and every rule must hold between the objects in their roles.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from core.errors import RuleFileError, TaskGroundingError
from learn.learned import LearnedTask
from learn.scene import SceneGraph
from learn.task import MOVED, REFERENCE, Rule
from perception import RELATIONS, PerceptionParams

GOALS_FILE = Path(__file__).with_name("goals.yaml")


@dataclass(frozen=True)
class GoalTemplate:
    rules: tuple[Rule, ...]
    goal: str
    fits: tuple[str, str, str, str] | None


@dataclass
class Grounding:
    """The objects (scene-graph ids) in each role, the goal template, what was refused and why."""

    roles: dict[str, str]
    template: GoalTemplate
    refused: list[str]

    def goal(self, ids: dict[str, str]) -> str:
        """The PDDL goal with the KB ids of the objects in their roles (``ids``: graph id -> KB id)."""
        return self.template.goal.format(**{role: ids[obj] for role, obj in self.roles.items()})


def goal_templates(path: Path = GOALS_FILE) -> list[GoalTemplate]:
    try:
        data = yaml.safe_load(path.read_text())
        entries = data["goals"]
        return [GoalTemplate(tuple(Rule(*row) for row in entry["rules"]), str(entry["goal"]),
                             tuple(entry["fits"]) if entry.get("fits") else None) for entry in entries]
    except (OSError, yaml.YAMLError, KeyError, TypeError) as error:
        raise RuleFileError(f"{path}: cannot read the goal templates: {error}") from None


def template_for(task: LearnedTask, templates: list[GoalTemplate]) -> GoalTemplate:
    """The first template whose rules the task contains (``TaskGroundingError`` if none)."""
    if not task.rules:
        raise TaskGroundingError(f"task {task.name!r} has no rules to ground ({task.why or 'learned nothing'})")
    for template in templates:
        if set(template.rules) <= set(task.rules):
            return template
    raise TaskGroundingError(f"task {task.name!r}: this robot has no goal for its rules "
                             f"({'; '.join(task.explain())}); goals known for: "
                             f"{', '.join(' '.join(r.as_row()) for t in templates for r in t.rules)}")


def _fits(scene: SceneGraph, inner_obj: str, inner_kind: str, outer_obj: str, outer_kind: str) -> tuple[bool, str]:
    inner = scene.features_of(inner_obj, inner_kind)
    outer = scene.features_of(outer_obj, outer_kind)
    a = np.sort(inner[0].bbox.extents[:2])
    b = np.sort(outer[0].bbox.extents[:2])
    if np.all(a <= b):
        return True, ""
    return False, (f"{inner_obj}'s {inner_kind} ({a[1]:.3f} x {a[0]:.3f} m) does not fit on {outer_obj}'s "
                   f"{outer_kind} ({b[1]:.3f} x {b[0]:.3f} m)")


def ground(task: LearnedTask, scene: SceneGraph, *, templates: list[GoalTemplate] | None = None,
           params: PerceptionParams = PerceptionParams()) -> Grounding:
    """The pair of objects that fills the roles best (most room to spare), or ``TaskGroundingError``
    naming the feature no object has, or why every pair that has them was refused."""
    if not task.rules:
        raise TaskGroundingError(f"task {task.name!r} has no rules to ground ({task.why or 'learned nothing'})")
    needs = {role: task.features(role) for role in (MOVED, REFERENCE)}
    having = {role: [o.id for o in scene.objects if needs[role] <= {f.type for f in scene.features_of(o.id)}]
              for role in needs}
    for role, objects in having.items():
        if not objects:
            missing = sorted(needs[role] - set().union(*({f.type for f in scene.features_of(o.id)}
                                                          for o in scene.objects)) or set())
            what = missing or sorted(needs[role])
            raise TaskGroundingError(f"task {task.name!r}: no object in the scene has "
                                     f"{' and '.join(what)} (needed for {role}); objects seen: {len(scene.objects)}")
    template = template_for(task, goal_templates() if templates is None else templates)
    refused, choices = [], []
    for moved in having[MOVED]:
        for reference in having[REFERENCE]:
            if moved == reference:
                continue
            roles = {MOVED: moved, REFERENCE: reference}
            if rules_hold(task.rules, scene, roles, params):
                continue                       # already done with this pair
            if template.fits:
                ok, why = _fits(scene, roles[template.fits[0]], template.fits[1], roles[template.fits[2]],
                                template.fits[3])
                if not ok:
                    refused.append(why)
                    continue
            room = _room(scene, roles, template)
            choices.append((-room, moved, reference))
    if not choices:
        raise TaskGroundingError(f"task {task.name!r}: no pair of objects can fill its roles: "
                                 f"{'; '.join(refused) or 'the only candidates already hold the rules'}")
    _, moved, reference = sorted(choices)[0]
    return Grounding({MOVED: moved, REFERENCE: reference}, template, refused)


def _room(scene: SceneGraph, roles: dict[str, str], template: GoalTemplate) -> float:
    if not template.fits:
        return 0.0
    inner = scene.features_of(roles[template.fits[0]], template.fits[1])[0].bbox.extents[:2]
    outer = scene.features_of(roles[template.fits[2]], template.fits[3])[0].bbox.extents[:2]
    return float(np.min(np.sort(outer) - np.sort(inner)))


def rules_hold(rules: list[Rule], scene: SceneGraph, roles: dict[str, str],
               params: PerceptionParams = PerceptionParams()) -> bool:
    """Every rule holds between some feature of each role's object (the recognisers decide)."""
    return all(rule_holds(rule, scene, roles, params) for rule in rules)


def rule_holds(rule: Rule, scene: SceneGraph, roles: dict[str, str], params: PerceptionParams = PerceptionParams()) -> bool:
    relate = RELATIONS.load(rule.relation)
    subjects = scene.features_of(roles[rule.subject_role], rule.subject_feature)
    objects = scene.features_of(roles[rule.object_role], rule.object_feature)
    return any(relate(a, b, params) for a in subjects for b in objects)
