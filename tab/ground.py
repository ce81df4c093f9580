"""Grounding: the nouns of a classified command resolved through the KB to instances.

A clue noun names an ontology class when it equals the class's name split at its capitals
(``CoffeeCan`` -> "coffee can") or one of its ``rdfs:label``s, compared word by word in the
singular, after the synonyms of ``tab/data/nouns.yaml``. Matches are ranked:

3. the whole label ("coffee can" -> CoffeeCan; "can" -> Can), with every subclass of the
   class ("can" -> the instances of CoffeeCan, SoupCan, ... when the ontology has ``Can``);
2. the label's head word ("can" -> CoffeeCan when no class is called "can");
1. a word of the label ("coffee" -> CoffeeCan).

"X of Y" is tried as the compound "Y X" first ("a can of soda" -> SodaCan), kept when it
names a class whole. The object is looked for among the instances under ``item_root``, the place among the
furniture under ``furniture_root`` (also by its role: "the display"); a noun naming
furniture better than items is the place ("put the can on the shelf"), else the place is
the furniture with the role ``home``. Several classes among the best candidates, or several
instances of a noun introduced by "the", make the grounding ambiguous; "a coffee can" with
two coffee cans is not (any one will do: the first the KB holds). Nothing about a
particular world is in here: classes, labels, roles and instances come from the KB.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from rdflib.namespace import RDFS

from kb.ontology import FURNITURE_ROLES
from tab import wordnet
from tab.classify import Classification
from core.errors import GroundingError
from tab.lexicon import classifier_params, noun_synonyms

EXACT, HEAD, WORD = 3, 2, 1
_HOW = {EXACT: "names", HEAD: "is the head word of", WORD: "is a word of"}
_CAPITALS = re.compile(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])")


@dataclass(frozen=True)
class Candidate:
    """One instance a noun may mean, with its class and why."""

    instance: str
    cls: str
    noun: str
    score: int  # 3 whole label, 2 head word, 1 a word of the label
    why: str


@dataclass(frozen=True)
class Grounding:
    """The instances a classified command's nouns resolve to, best first, and the target place."""

    classification: Classification
    candidates: tuple[Candidate, ...]
    place: str | None
    place_why: str
    ambiguous: bool
    unknown_nouns: tuple[str, ...]  # clue nouns that name no item and no furniture
    reason: str
    place_candidates: tuple[Candidate, ...] = ()

    @property
    def unknown_noun(self) -> bool:
        """True when no noun of the command names an item of the KB."""
        return not self.candidates

    @property
    def instance(self) -> str | None:
        """The object, when the grounding is unambiguous."""
        return self.candidates[0].instance if self.candidates and not self.ambiguous else None


def words_of(name: str) -> str:
    """A class name as words: ``CoffeeCan`` -> "coffee can", ``TVStand`` -> "tv stand"."""
    return _CAPITALS.sub(" ", name).lower()


def _singular(phrase: str) -> tuple[str, ...]:
    return tuple(wordnet.lemma(token, "n") for token in phrase.lower().split())


def _labels(kb, cls: str) -> set[tuple[str, ...]]:
    labels = {_singular(words_of(cls))}
    for label in kb.ontology.graph.objects(kb.ontology.iri(cls), RDFS.label):
        labels.add(_singular(str(label)))
    return labels


def _variants(noun: str) -> list[tuple[str, ...]]:
    """The noun and its synonyms (whole phrase, then word by word), each in the singular."""
    synonyms = _singular_synonyms()
    out = [_singular(noun)] + [_singular(s) for s in synonyms.get(_singular(noun), ())]
    tokens = noun.split()
    for i, token in enumerate(tokens):
        for alternative in synonyms.get(_singular(token), ()):
            out.append(_singular(" ".join(tokens[:i] + [alternative] + tokens[i + 1:])))
    return list(dict.fromkeys(out))


@lru_cache(maxsize=1)
def _singular_synonyms() -> dict[tuple[str, ...], tuple[str, ...]]:
    """The synonyms of ``tab/data/nouns.yaml`` keyed by the singular ("crisps" and "crisp" alike)."""
    return {_singular(word): alternatives for word, alternatives in noun_synonyms().items()}


def _score(variant: tuple[str, ...], label: tuple[str, ...]) -> int:
    if variant == label:
        return EXACT
    if len(variant) == 1 and label and variant[0] == label[-1]:
        return HEAD
    if set(variant) <= set(label):
        return WORD
    return 0


def _class_labels(kb, root: str) -> dict[str, set[tuple[str, ...]]]:
    """class -> its labels as singular words, for the classes under ``root`` (read per call:
    a KB's ontology may grow, and caching by the KB object would outlive it)."""
    return {cls: _labels(kb, cls) for cls in kb.ontology.subclasses(root)}


def _class_scores(kb, noun: str, labels: dict[str, set[tuple[str, ...]]]) -> dict[str, tuple[int, str]]:
    """class -> (score, why) for the classes of ``labels`` that ``noun`` names."""
    ontology = kb.ontology
    classes = tuple(labels)
    best: dict[str, tuple[int, str]] = {}
    for variant in _variants(noun):
        for cls in classes:
            for label in labels[cls]:
                score = _score(variant, label)
                if score and score > best.get(cls, (0, ""))[0]:
                    best[cls] = (score, f"{' '.join(variant)!r} {_HOW[score]} class {cls} ({' '.join(label)!r})")
    for cls, (score, why) in list(best.items()):
        if score == EXACT:  # a whole-label match takes the class's subclasses along
            for sub in ontology.subclasses(cls):
                if best.get(sub, (0, ""))[0] < EXACT:
                    best[sub] = (EXACT, f"{why}; {sub} is a subclass of {cls}" if sub != cls else why)
    return best


def _candidates(kb, noun: str, labels: dict[str, set[tuple[str, ...]]], instances: list[str]) -> list[Candidate]:
    scores = _class_scores(kb, noun, labels)
    out = []
    for instance in instances:
        cls = kb.class_of(instance)
        if cls in scores:
            score, why = scores[cls]
            out.append(Candidate(instance, cls, noun, score, why))
    return out


def _role_candidates(kb, noun: str) -> list[Candidate]:
    role = _singular(noun)
    if len(role) != 1 or role[0] not in FURNITURE_ROLES:
        return []
    return [Candidate(f, kb.class_of(f), noun, EXACT, f"{noun!r} names the role {role[0]!r} of {f}")
            for f in kb.with_role(role[0])]


def _best(candidates: list[Candidate]) -> list[Candidate]:
    """One candidate per instance (its best match), best first; ties keep noun order, then KB order."""
    seen: dict[str, Candidate] = {}
    for candidate in candidates:
        if candidate.instance not in seen or candidate.score > seen[candidate.instance].score:
            seen[candidate.instance] = candidate
    order = {c.instance: i for i, c in enumerate(candidates)}
    return sorted(seen.values(), key=lambda c: (-c.score, order[c.instance]))


def _home(kb) -> tuple[str | None, str]:
    homes = kb.with_role("home")
    if len(homes) == 1:
        return homes[0], f"{homes[0]} has the role 'home' (where the user is served)"
    return None, f"expected one furniture with the role 'home', the KB has {homes or 'none'}"


def ground(classification: Classification, kb) -> Grounding:
    """Resolve the clue nouns of ``classification`` to the KB's instances (see the module docstring)."""
    params = classifier_params()
    items = kb.individuals(params.item_root)
    furniture = kb.individuals(params.furniture_root)
    item_labels, furniture_labels = _class_labels(kb, params.item_root), _class_labels(kb, params.furniture_root)
    objects, places, unknown = [], [], []
    nouns = list(classification.clues.nouns)
    indefinite = set(classification.clues.indefinite)
    for container, content in classification.clues.of_phrases:
        # "a can of soda" may name the class "soda can": tried first, kept only if it names one exactly
        compound = f"{content} {container}"
        exact = [c for c in _candidates(kb, compound, item_labels, items) if c.score == EXACT]
        if exact:
            objects.extend(exact)
            nouns = [n for n in nouns if n not in (container, content)]
            if container in indefinite:  # "a can of soda": any soda can
                indefinite.add(compound)
    for noun in nouns:
        as_item = _candidates(kb, noun, item_labels, items)
        as_place = _role_candidates(kb, noun) + _candidates(kb, noun, furniture_labels, furniture)
        item_score = max((c.score for c in as_item), default=0)
        place_score = max((c.score for c in as_place), default=0)
        if place_score > item_score:
            places.extend(as_place)
        elif as_item:
            objects.extend(as_item)
        else:
            unknown.append(noun)
    ranked = _best(objects)
    place_ranked = _best(places)
    top_places = [c for c in place_ranked if c.score == place_ranked[0].score] if place_ranked else []
    if top_places:
        place = top_places[0].instance if len(top_places) == 1 else None
        place_why = top_places[0].why if place else (f"the place {top_places[0].noun!r} is ambiguous: "
                                                      f"{', '.join(c.instance for c in top_places)}")
    else:
        place, place_why = _home(kb)
    ambiguous, reason = _ambiguity(ranked, classification, unknown, indefinite)
    return Grounding(classification, tuple(ranked), place, place_why, ambiguous or place is None, tuple(unknown),
                     reason if place is not None or ambiguous else place_why, tuple(place_ranked))


def _ambiguity(ranked: list[Candidate], classification: Classification, unknown: list[str],
               indefinite: set[str]) -> tuple[bool, str]:
    if not ranked:
        nouns = classification.clues.nouns
        return False, (f"unknown noun(s) {', '.join(map(repr, unknown))}: no item class of the KB is named so"
                       if nouns else "the command names no object")
    top = [c for c in ranked if c.score == ranked[0].score]
    classes = list(dict.fromkeys(c.cls for c in top))
    if len(classes) > 1:
        return True, f"{top[0].noun!r} may mean {len(classes)} classes: {', '.join(classes)}"
    if len(top) > 1 and top[0].noun not in indefinite:
        return True, (f"{top[0].noun!r} (not introduced by 'a'/'some') may mean {len(top)} instances of "
                      f"{classes[0]}: {', '.join(c.instance for c in top)}")
    if len(top) > 1:
        return False, (f"'a {top[0].noun}': any of {len(top)} instances of {classes[0]} will do; "
                       f"{top[0].instance} is the first the KB holds")
    return False, top[0].why


def goal_for(grounding: Grounding) -> str:
    """``(on INSTANCE PLACE)`` for an unambiguous grounding of a command that moves an object."""
    category = grounding.classification.category
    if category not in classifier_params().object_categories:
        raise GroundingError(f"command {grounding.classification.text!r}: category {category!r} moves no object "
                             f"(object_categories in tab/data/classifier.yaml); no (on ...) goal")
    if grounding.ambiguous or grounding.instance is None or grounding.place is None:
        raise GroundingError(f"command {grounding.classification.text!r}: no single goal: {grounding.reason}")
    return f"(on {grounding.instance} {grounding.place})"
