"""Task hypotheses from a before/after pair, merged over demonstrations into rules.

A rule is a relation between a feature of one role and a feature of another, e.g.
``object_1 base touching object_0 surface``. Roles come from the part an object plays in
the change, never from its id or class: ``object_1`` is the object the demonstration
moved, ``object_0`` the one it was put in relation to (the one most new relations join it
to). The hypothesis of one demonstration is every such relation present after and absent
before (the paper's section 3.8); merging keeps the rules that at least ``min_support`` of
the demonstrations share (all of them by default: section 3.9; fewer is the remedy the
paper's Discussion names for a recogniser that misses once).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

from core.errors import DemonstrationError
from learn.scene import SceneGraph
from perception import CONVERSES, VERTICAL

MOVED, REFERENCE = "object_1", "object_0"
ROLES = (REFERENCE, MOVED)


@dataclass(frozen=True, order=True)
class Rule:
    """``subject_role``'s ``subject_feature`` ``relation`` ``object_role``'s ``object_feature``."""

    subject_role: str
    subject_feature: str
    relation: str
    object_role: str
    object_feature: str

    def explain(self) -> str:
        """The rule in words: "object_1's base must touch object_0's surface"."""
        verb = {"touching": "touch", "above": "be above", "below": "be below", "inside": "be inside"}.get(
            self.relation, f"be {self.relation.replace('_', ' ')}")
        return f"{self.subject_role}'s {self.subject_feature.replace('_', ' ')} must {verb} " \
               f"{self.object_role}'s {self.object_feature.replace('_', ' ')}"

    def as_row(self) -> list[str]:
        return [self.subject_role, self.subject_feature, self.relation, self.object_role, self.object_feature]


    def canonical(self) -> "Rule":
        """The same fact with the moved object as subject where the relation has a converse
        (``object_0 surface below object_1 mass_center`` is ``object_1 mass_center above object_0 surface``)."""
        if self.subject_role == REFERENCE and self.object_role == MOVED and self.relation in CONVERSES:
            return Rule(self.object_role, self.object_feature, CONVERSES[self.relation], self.subject_role,
                        self.subject_feature)
        return self


@dataclass(frozen=True)
class Hypothesis:
    """One demonstration's rules; ``why`` says why there are none when the set is empty.

    ``heights``: (role, higher feature, lower feature) for every two feature types of one
    object that stand one above the other in the after scene (what ``reduce`` needs)."""

    rules: frozenset[Rule]
    why: str = ""
    heights: frozenset = frozenset()


def hypothesis(before: SceneGraph, after: SceneGraph, moved: list[str], *, what: str = "demonstration") -> Hypothesis:
    """The relations the demonstration created between the moved object and another one.

    Raises ``DemonstrationError`` when nothing moved or more than one object did."""
    if not moved:
        raise DemonstrationError(f"{what}: nothing changed between the before and the after scene")
    if len(moved) > 1:
        raise DemonstrationError(f"{what}: {len(moved)} objects moved; a demonstration shows one change "
                                 f"(one object put in relation to another)")
    (mover,) = moved
    created = after.typed_relations() - before.typed_relations()
    joined = Counter(b if a == mover else a for a, _, _, b, _ in created if mover in (a, b) and a != b)
    if not joined:
        return Hypothesis(frozenset(), f"{what}: the moved object is in no new relation with another object")
    reference = max(sorted(joined), key=lambda o: joined[o])
    roles = {mover: MOVED, reference: REFERENCE}
    rules = frozenset(Rule(roles[a], fa, relation, roles[b], fb).canonical() for a, fa, relation, b, fb in created
                      if {a, b} == {mover, reference})
    return Hypothesis(rules, heights=frozenset(_heights(after, roles)))


def _heights(scene: SceneGraph, roles: dict[str, str], margin_m: float = 0.01):
    """(role, high, low) where every ``high`` feature of the object is above every ``low`` one."""
    for obj, role in roles.items():
        kinds: dict[str, list[float]] = {}
        for feature in scene.features_of(obj):
            kinds.setdefault(feature.type, []).append(float(feature.center[2]))
        for high, zs_high in kinds.items():
            for low, zs_low in kinds.items():
                if high != low and min(zs_high) > max(zs_low) + margin_m:
                    yield role, high, low


def _ends(rule: Rule) -> frozenset:
    return frozenset({(rule.subject_role, rule.subject_feature), (rule.object_role, rule.object_feature)})


def _rests_on(rule: Rule, rules) -> bool:
    """``touching`` follows from one feature ``inside`` the other and one ``below`` / ``above`` it:
    in a settled after scene a thing around another with its centre lower rests on it (a hole
    around a peg, below it, hangs on it), so the contact says nothing the two do not."""
    if rule.relation != "touching":
        return False
    ends = _ends(rule)
    related = {other.relation for other in rules if other != rule and _ends(other) == ends}
    return "inside" in related and bool(related & set(VERTICAL))


def reduce(rules: list[Rule], heights: set) -> list[Rule]:
    """Drop the rules that others imply through an object's own feature heights (a minimal set).

    ``X above r.B`` follows from ``X above r.S`` when S stands above B in r, from ``X touching
    r.S`` likewise, and from ``X' above r.B`` when X stands above X' in its own object
    (and the same downwards for ``below``); ``X touching Y`` from ``inside`` and a vertical
    relation between the same two features (``_rests_on``)."""
    kept = {rule for rule in rules if not _rests_on(rule, rules)}
    for rule in sorted(rules):
        upward = VERTICAL.get(rule.relation)
        if upward is None:
            continue
        s_role, o_role = rule.subject_role, rule.object_role

        def over(role, a, b):   # a is on the far side of b in the relation's direction
            return (role, a, b) in heights if upward else (role, b, a) in heights

        implied = any(other in kept and other != rule and (
            (other.subject_feature == rule.subject_feature and other.relation in (rule.relation, "touching")
             and other.object_role == o_role and over(o_role, other.object_feature, rule.object_feature))
            or (other.object_feature == rule.object_feature and other.relation == rule.relation
                and other.subject_role == s_role and over(s_role, rule.subject_feature, other.subject_feature)))
            for other in rules if other.subject_role == s_role and other.object_role == o_role)
        if implied:
            kept.discard(rule)
    return sorted(kept)


def merge(hypotheses: list[Hypothesis], min_support: int | None = None, *,
          minimal: bool = True) -> tuple[list[Rule], dict[Rule, int]]:
    """Rules found in at least ``min_support`` hypotheses (default: all), sorted, reduced to a
    minimal set (``reduce``, with the feature heights every demonstration showed) unless
    ``minimal`` is false; and each rule's count."""
    counts: Counter = Counter()
    for h in hypotheses:
        counts.update(h.rules)
    need = len(hypotheses) if min_support is None else min(int(min_support), len(hypotheses))
    rules = sorted(rule for rule, n in counts.items() if n >= max(1, need))
    if minimal and hypotheses:
        heights = set.intersection(*(set(h.heights) for h in hypotheses))
        rules = reduce(rules, heights)
    return rules, dict(counts)
