"""The verb-based task classifier of the thesis (section 3.3).

A command is parsed (Link Grammar), its useful verb picked (carrier verbs such as "help",
"could", "mind" are skipped: "could you help me walk upstairs" -> "walk"), the verb's
feature vector over the 12 nouns of eq. 3.1 read from Table 3.1 (``tab/data/verbs.yaml``),
and its cosine similarity (eq. 3.2) to each category keyword's vector computed; the
nearest category wins. A verb missing from the table is mapped through WordNet (synonyms,
then hypernyms, breadth-first) to the nearest verb of the table. No usable verb gives an
``unclassified`` result with the reason, never a guess.

Bad input: a command that is not a string, is empty, is longer than
``max_command_chars`` or ``max_command_words`` (``tab/data/classifier.yaml``) or holds a
character a spoken sentence does not (``'); DROP TABLE tasks; --``, ``X), shell(rm``) raises ``CommandError``; a
well-formed sentence without a usable verb, or not in English, is ``unclassified``.
Nothing of the text reaches Prolog, SQL or a shell from here.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

from core.errors import CommandError  # noqa: F401  (raised by check_command; tab.classify's public name)
from tab import fragments, frames, roles, spelling, stages, verb_choice, wordnet
from tab.lexicon import (ClassifierParams, VerbTable, classifier_params, close_categories, cosine,  # noqa: F401
                         similarities, verb_table)
from tab.parse import Parse, VerbPhrase, carriers, nouns, of_phrases, parse, particle_indices, verbs
from tab.text import check_command, spelled_out  # noqa: F401  (check_command: tab.classify's public name)

UNCLASSIFIED = "unclassified"
_NO_LINKAGE = "the parser links no structure"


@dataclass(frozen=True)
class Clues:
    """What else the command says, as lowercase lemmas in sentence order (retrieval's clues, chapter 4.3)."""

    nouns: tuple[str, ...] = ()
    adjectives: tuple[str, ...] = ()
    adverbs: tuple[str, ...] = ()
    indefinite: tuple[str, ...] = ()  # the nouns introduced by "a", "an", "some", "any": any instance will do
    of_phrases: tuple[tuple[str, str], ...] = ()  # (container, content) of each "X of Y": ("can", "soda")


@dataclass(frozen=True)
class Classification:
    """The task category of one command and why."""

    text: str
    category: str  # pass, move, feed, support or "unclassified"
    verb: str | None  # the verb of Table 3.1 whose vector was used
    clues: Clues
    similarity: dict[str, float] = field(default_factory=dict)  # category -> cosine similarity
    reason: str = ""
    mapped_from: str | None = None  # the command's own verb, when WordNet mapped it to ``verb``
    ambiguous_between: tuple[str, ...] = ()  # categories within the margin of the best, when more than one
    steps: tuple[str, ...] = ()  # the named stages that decided, in order ("table: ...", "desire: ...")
    # the verbs of the sentence's parse (phrasal units joined), in order: a feature of the learned stage;
    # None when the sentence was not parsed into words
    parsed_verbs: tuple[str, ...] | None = field(default=None, compare=False, repr=False)

    @property
    def classified(self) -> bool:
        return self.category != UNCLASSIFIED

    @property
    def ambiguous(self) -> bool:
        return len(self.ambiguous_between) > 1


def classify(text: str, *, table: VerbTable | None = None, params: ClassifierParams | None = None,
             learned: bool = True) -> Classification:
    """The task category of a spoken command (already transcribed to text).

    ``table`` and ``params`` default to ``tab/data/verbs.yaml`` and ``tab/data/classifier.yaml``;
    ``learned=False`` stops after the rule stages (the learned stage's input, ``tab/learned.py``)."""
    result = _rules(text, table, params)
    if not learned:
        return result
    from tab.learned import decide  # the final stage reads the rules' answer

    return decide(result)


def _rules(text: str, table: VerbTable | None, params: ClassifierParams | None) -> Classification:
    """The thesis's Table 3.1 stage and the rule stages after it, sentence by sentence."""
    params, table = params or classifier_params(), table or verb_table()
    command = check_command(text, params)
    # several sentences ("Can I get some help with my soup? I can't lift the spoon."): the
    # parser links one; the first that names a task gives it, the others say why
    sentences = [s for s in re.split(r"(?<=[.?!])\s+(?=\S)", command) if s]
    results = []
    for sentence in sentences:
        results.append(_sentence(command, sentence, table, params))
        if results[-1].reason.startswith(_NO_LINKAGE) and "," in sentence:
            # a sentence too long to link whole ("Sorry to bother you, but would you mind passing
            # me the remote?"): its clauses between commas, the first that names a task
            for clause in (c.strip() for c in sentence.split(",")):
                if clause and any(ch.isalpha() for ch in clause):
                    results.append(_sentence(command, clause, table, params))
                    if results[-1].classified:
                        break
        if results[-1].classified:
            break
    return results[-1] if results[-1].classified else results[0]


def _sentence(command: str, sentence: str, table: VerbTable, params: ClassifierParams) -> Classification:
    """One sentence of the command through the parser and the stages."""
    # the parser's dictionary knows words in lower case or capitalised, not shouted
    parsed = parse(spelled_out(sentence.lower() if sentence.isupper() else sentence, params))
    clues = clues_of(parsed, params)
    words = [w for w in parsed.words if any(c.isalpha() for c in w.text)]
    unknown = [w.text for w in words if not w.known]
    if not parsed.words:
        return Classification(command, UNCLASSIFIED, None, clues,
                              reason=f"{_NO_LINKAGE} over the sentence (more than "
                                     f"{params.max_unlinked_words} words would stay unlinked)")
    if not words:
        return Classification(command, UNCLASSIFIED, None, clues, reason="no words in the command")
    # English typed in haste: some word English as typed, every other one typing slip from one
    # ("brng the blnket"; not "Hola", one slip from "hole")
    if len(unknown) / len(words) > params.max_unknown_word_fraction and (
            len(unknown) == len(words) or not all(map(spelling.correction, unknown))):
        return Classification(command, UNCLASSIFIED, None, clues,
                              reason=f"not English: {len(unknown)} of {len(words)} words unknown to the parser's "
                                     f"English dictionary ({', '.join(unknown[:5])})")
    parsed, clues, slips = _respelled(parsed, unknown, params)
    result = replace(_classified(command, parsed, clues, table, params),
                     parsed_verbs=tuple(v.phrasal or v.lemma for v in verbs(parsed)))
    if slips:
        steps = (f"spelling: {slips} (one typing slip away: the likeliest word, tab/spelling.py)", *result.steps)
        result = replace(result, steps=steps, reason="; ".join(steps))
    return result


def _respelled(parsed: Parse, unknown: list[str], params: ClassifierParams) -> tuple[Parse, Clues, str]:
    """The command parsed again with its unknown words respelled (``tab.spelling``), its clues,
    and what was respelled ("'brign' as 'bring'"); the parse as it was when nothing is."""
    fixes = {word: fixed for word in unknown if (fixed := spelling.correction(word))}
    if fixes:
        text = parsed.text
        for word, fixed in fixes.items():
            text = re.sub(rf"\b{re.escape(word)}\b", fixed, text)
        again = parse(text)
        if again.words:
            return again, clues_of(again, params), ", ".join(f"{w!r} as {f!r}" for w, f in fixes.items())
    return parsed, clues_of(parsed, params), ""


def _classified(command: str, parsed: Parse, clues: Clues, table: VerbTable, params: ClassifierParams) -> Classification:
    """The stages on a parsed command (module docstring; ``tab/stages.py``, ``tab/frames.py``)."""
    found, carrying = verbs(parsed), carriers(parsed)
    if (said := stages.speech_act(parsed, found)) is not None:
        return Classification(command, UNCLASSIFIED, None, clues, reason=f"rejected: {said}", steps=(said,))
    if (mouth := frames.to_mouth(parsed)) is not None:
        return _staged(command, clues, stages.Staged("feed", None, None, (mouth,)), table)
    if (placed := fragments.thing_to_place(parsed)) is not None:
        return _staged(command, clues, placed, table)
    if (alongside := roles.moving_alongside(parsed)) is not None:
        return _staged(command, clues, stages.Staged("support", None, None, (alongside,)), table)
    found = frames.addressed_first(parsed, frames.without_statements(parsed, frames.without_negated(parsed, found)))
    carrying |= frames.carried_by_objects(parsed, found, frozenset(params.carrier_verbs))
    result = _addressed_stages(command, parsed, clues, table, params, found, carrying) \
        or _verb_stages(command, parsed, clues, table, params, found, carrying)
    if not result.classified and (staged := fragments.fragment(parsed, table, frozenset(params.not_clues))):
        steps = (*result.steps, *staged.steps)
        if staged.category == UNCLASSIFIED:  # the fragment names why it asks for none of the tasks
            return replace(result, steps=steps, reason="; ".join(steps))
        return replace(_staged(command, clues, staged, table), steps=steps, reason="; ".join(steps))
    return result


def _addressed_stages(command: str, parsed: Parse, clues: Clues, table: VerbTable, params: ClassifierParams,
                      found: list[VerbPhrase], carrying: set[int]) -> Classification | None:
    """Stage "addressed": in a sentence that also tells ("I've been sitting here ... so would you
    help me eat it"), the verbs asked of the robot (``frames.addressed``) through the verb stages
    alone first; None when there are none, or no other content verb tells, or they decide nothing."""
    asked = [v for v in found if frames.addressed(parsed, v.index)]
    if not asked or not verb_choice.content_verbs([v for v in found if v not in asked], carrying, params):
        return None
    result = _verb_stages(command, parsed, clues, table, params, asked, carrying)
    if not result.classified:
        return None
    names = ", ".join(repr(v.phrasal or v.lemma) for v in asked)
    steps = (f"addressed: {names} asked of the robot, the other verbs tell", *result.steps)
    return replace(result, steps=steps, reason="; ".join(steps))


def _verb_stages(command: str, parsed: Parse, clues: Clues, table: VerbTable, params: ClassifierParams,
                 found: list[VerbPhrase], carrying: set[int]) -> Classification:
    """The stages on the command's verbs: desire, table, wordnet, arguments, frame."""
    staged = stages.desire(parsed, found, carrying, table) or roles.asked_for_with_for(parsed, found, table)
    if staged is not None:
        return _staged(command, clues, staged, table)
    chosen = verb_choice.table_verb(parsed, found, carrying, table, params)
    if chosen is not None and (leant := roles.addressee_part(parsed, chosen[3])):
        steps = (*chosen[2], leant)
        return Classification(command, "support", chosen[0], clues, similarities(chosen[0], table),
                              reason="; ".join(steps), steps=steps)
    if chosen is not None and (moved := stages.speaker_moved(parsed, chosen[3], chosen[0], table)):
        verb = chosen[0]
        steps = (*chosen[2], moved)
        return Classification(command, "support", verb, clues, similarities(verb, table), reason="; ".join(steps),
                              steps=steps)
    if chosen is None:
        chosen = verb_choice.mapped_verb(parsed, found, carrying, table, params)
    if isinstance(chosen, str):
        carried = [v.index for v in found if v.lemma in params.carrier_verbs or v.index in carrying]
        staged = stages.help_frame(parsed, carried, table) or frames.help_with(parsed, table,
                                                                              frozenset(params.carrier_verbs))
        if staged is not None:
            return _staged(command, clues, staged, table)
        for verb in verb_choice.content_verbs(found, carrying, params):
            if (argued := frames.arguments(parsed, verb, table)) is not None:
                return Classification(command, argued[0], None, clues, reason=f"{chosen}; {argued[1]}",
                                      steps=(argued[1],), mapped_from=verb.phrasal or verb.lemma)
        return Classification(command, UNCLASSIFIED, None, clues, reason=f"rejected: {chosen}",
                              steps=(f"rejected: {chosen}",))
    verb, mapped_from, steps, phrase = chosen
    scores = similarities(verb, table)
    if max(scores, key=scores.get) == "pass" and (lent := roles.lent_body_part(parsed, phrase, table)):
        steps = (*steps, *lent[1].split("; "))  # "give me a hand with these boxes"
        return Classification(command, lent[0], verb if lent[0] != UNCLASSIFIED else None, clues, scores,
                              mapped_from=mapped_from,
                              reason="; ".join(steps), steps=steps)
    best = max(scores.values())
    if best <= 0.0:
        why = f"rejected: the verb {verb!r} is like no category (all similarities 0)"
        return Classification(command, UNCLASSIFIED, verb, clues, scores, mapped_from=mapped_from, reason=why,
                              steps=(*steps, why))
    ranked = sorted(scores, key=lambda c: (-scores[c], list(table.categories).index(c)))
    category, ambiguous = ranked[0], close_categories(scores, params.ambiguity_margin)
    if mapped_from is not None and category in ("pass", "move") and "hypernym" in steps[-1] \
            and not stages.has_noun(parsed):
        why = (f"rejected: {mapped_from!r} reaches {verb!r} only through hypernyms, and the command names "
               f"nothing to {category}")
        return Classification(command, UNCLASSIFIED, None, clues, scores, mapped_from=mapped_from, reason="; ".join(
            (*steps, why)), steps=(*steps, why))
    if mapped_from is not None and category in ("pass", "move") and stages.object_of(parsed, phrase.index) is None \
            and frames.path_to_abstract(parsed, phrase.index):
        why = f"rejected: {mapped_from!r} has no object to {category}, and its path leads to no place (a figure of speech)"
        return Classification(command, UNCLASSIFIED, None, clues, scores, mapped_from=mapped_from, reason="; ".join(
            (*steps, why)), steps=(*steps, why))
    if category != "support" and (path := stages.path_to_support(parsed, phrase, table)):
        steps = (*steps, path)
        return Classification(command, "support", verb, clues, scores, reason="; ".join(steps),
                              mapped_from=mapped_from, steps=steps)
    if mapped_from is not None and (moved := stages.speaker_moved(parsed, phrase, verb, table)):
        steps = (*steps, moved)
        return Classification(command, "support", verb, clues, scores, reason="; ".join(steps),
                              mapped_from=mapped_from, steps=steps)
    category, more = _role_stages(parsed, phrase, category, verb, mapped_from, table, scores)
    steps, ambiguous = (*steps, *more), (ambiguous if not more else ())
    if category == UNCLASSIFIED:
        return Classification(command, UNCLASSIFIED, None, clues, scores, reason="; ".join(steps),
                              mapped_from=mapped_from, steps=steps)
    if (checked := frames.object_check(parsed, phrase, category, params.object_categories)) is not None:
        category, step = checked
        steps, ambiguous = (*steps, step), ()
        if category == UNCLASSIFIED:
            return Classification(command, UNCLASSIFIED, None, clues, scores, reason="; ".join(steps),
                                  mapped_from=mapped_from, steps=tuple(steps))
    return Classification(command, category, verb, clues, scores, reason="; ".join(steps), mapped_from=mapped_from,
                          ambiguous_between=ambiguous, steps=tuple(steps))


def _role_stages(parsed: Parse, phrase: VerbPhrase, category: str, verb: str, mapped_from: str | None,
                 table: VerbTable, scores: dict[str, float]) -> tuple[str, tuple[str, ...]]:
    """Stages purpose, recipient/object (a mapped verb), goal and patient on the chosen verb:
    (category, the steps that changed it), ``tab/roles.py``."""
    steps: tuple[str, ...] = ()
    if category == "support" and (purpose := roles.purpose_of_held_thing(parsed, phrase)) is not None:
        category, steps = "feed", (purpose,)  # "hold up the straw so I can sip"
    elif mapped_from is not None:
        category, more = stages.after_mapping(parsed, phrase, category, verb, table, scores)
        steps = tuple(more)
    if category == "move" and (goal := roles.final_goal_is_speaker(parsed, phrase.index)) \
            and roles.has_object(parsed, phrase):
        category, steps = "pass", (*steps, f"goal: {goal!r} makes the speaker's place the goal of what "
                                           f"{phrase.lemma!r} moves: a hand-over; pass")
    if (tended := roles.animal_patient(parsed, phrase, category)) is not None:
        category, steps = UNCLASSIFIED, (*steps, tended)  # "feed the cat"
    return category, steps


def _staged(command: str, clues: Clues, staged: stages.Staged, table: VerbTable) -> Classification:
    """A classification a later stage decided; its verb is the table verb WordNet maps the
    command's verb to when that verb is of the same category ("want" -> need), else the keyword."""
    verb = table.categories[staged.category]
    if staged.mapped_from in table.vectors:  # a table verb ("I need some water"): kept when its row agrees
        scores = similarities(staged.mapped_from, table)
        if max(scores, key=lambda c: (scores[c], -list(table.categories).index(c))) == staged.category:
            return Classification(command, staged.category, staged.mapped_from, clues, scores,
                                  reason="; ".join(staged.steps), steps=staged.steps)
    elif staged.mapped_from:
        params = classifier_params()
        mapping = wordnet.nearest_sense(staged.mapped_from, tuple(sorted(table.senses.items())),
                                        max_depth=params.wordnet_max_depth, max_synsets=params.wordnet_max_synsets,
                                        dominant_fraction=stages.sense_params().dominant_fraction)
        if mapping is not None:
            scores = similarities(mapping.known, table)
            if max(scores, key=lambda c: (scores[c], -list(table.categories).index(c))) == staged.category:
                verb = mapping.known
    return Classification(command, staged.category, verb, clues, similarities(verb, table),
                          reason="; ".join(staged.steps), mapped_from=staged.mapped_from, steps=staged.steps)


def clues_of(parsed: Parse, params: ClassifierParams | None = None) -> Clues:
    """Nouns (compounds joined), adjectives and adverbs of the command, as lowercase lemmas."""
    params = params or classifier_params()
    found_nouns = nouns(parsed)
    particles = particle_indices(parsed)
    adjectives, adverbs = [], []
    for word in parsed.words:
        lemma = word.lemma
        if lemma in params.not_clues or word.index in particles:
            continue
        if word.pos == "adjective":
            adjectives.append(lemma)
        elif word.pos == "adverb" or (word.pos == "particle" and not parsed.linked(word.index, "J")):
            adverbs.append(lemma)
        elif word.pos == "other" and any(parsed.links[i][1].startswith("MVa") and word.index in
                                         (parsed.links[i][0], parsed.links[i][2]) for i in range(len(parsed.links))):
            adverbs.append(lemma)  # an adverb the dictionary gives no subscript ("together", "quickly")
    indefinite = tuple(lemma for index, lemma in found_nouns if _indefinite(parsed, index))
    return Clues(tuple(lemma for _, lemma in found_nouns), tuple(adjectives), tuple(adverbs), indefinite,
                 tuple(of_phrases(parsed)))


_INDEFINITE = frozenset({"a", "an", "some", "any", "another"})


def _indefinite(parsed: Parse, head: int) -> bool:
    return any(parsed.words[i].text.lower() in _INDEFINITE for i in parsed.linked(head, "D") if i < head)
