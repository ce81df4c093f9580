"""More stages of the classifier (``tab/classify.py``, after ``tab/stages.py``): who does what
to which thing, read from the Link Grammar linkage and WordNet (issue 31, second round).

* **negation** -- a verb under "not", "n't", "never" ("I can't hold the spoon", "I can't stand
  that neighbour") says what the user cannot or does not want; it is never the task.
* **help** -- "help" as a noun is a carrier like the verb ("I need help drinking my juice",
  "can I get some help moving the bed"): the verb it carries (``Mg``) or the object of its
  "with" ("some help with my soup") says the task, not the desire verb around it.
* **complement** -- an object with a participle ("I want the sofa moved"): the participle is
  the task, the desire verb carries it.
* **portion** -- an object that is a portion taken by mouth ("a spoonful", "another sip"): feed.
* **mouth** -- an object sent to the speaker's mouth or lips ("hold the cup to my lips"): feed.
* **physical** -- the object of a pass, move or feed verb is a physical thing; "give me a
  minute", "take care", "some advice" name none: rejected.
* **arguments** -- a physical verb neither the table nor WordNet's mapping reaches ("snag",
  "toss", "hoist") is read by its arguments (``physical_verb_lexnames`` in senses.yaml).
* **fragment** -- no verb: ``tab/fragments.py``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from core.errors import LanguageDataError
from tab import wordnet
from tab.lexicon import DATA_DIR, VerbTable, load_data
from tab.parse import Parse, VerbPhrase, nouns
from tab.stages import Staged, column_categories, governors, object_columns, object_of, sense_params

_WH_WORDS = frozenset("how what where when why which who whether".split())  # closed class
_NEGATIONS = ("not", "never", "n't", "cannot")  # English's closed class of verb negators
_PRONOUNS = frozenset("i me we us you it him her them this that these those one".split())  # closed class


@dataclass(frozen=True)
class FrameParams:
    portions: tuple[tuple[str, str], ...]
    mouth: tuple[tuple[str, str], ...]
    physical_lexnames_noun: frozenset[str]
    traversed: frozenset[str]
    physical_lexnames: frozenset[str]
    consumption_lexnames: frozenset[str]
    operated: tuple[tuple[str, str], ...] = ()
    body_destinations: tuple[tuple[str, str], ...] = ()
    into_words: frozenset[str] = frozenset()


@lru_cache(maxsize=1)
def frame_params() -> FrameParams:
    data = load_data("senses.yaml")
    try:
        return FrameParams(tuple((str(s), "portion") for s in data["feeding_portions"]),
                           tuple((str(s), "mouth") for s in data["feeding_destinations"]),
                           frozenset(data["physical_noun_lexnames"]), frozenset(data["traversed_columns"]),
                           frozenset(data["physical_verb_lexnames"]), frozenset(data["consumption_verb_lexnames"]),
                           tuple((str(s), "operated") for s in data["operated_in_place"]),
                           tuple((str(s), "destination") for s in data["body_destinations"]),
                           frozenset(str(w) for w in data["into_body_words"]))
    except (KeyError, TypeError) as exc:
        raise LanguageDataError(f"{DATA_DIR / 'senses.yaml'}: missing or malformed field: {exc}") from exc


def negated(parsed: Parse, index: int) -> bool:
    """The verb at ``index``, or a modal governing it, is negated ("can't stand", "don't let")."""
    for verb in governors(parsed, index):
        text = parsed.words[verb].text.lower()
        if text.endswith(_NEGATIONS) and text != "not" or any(
                parsed.words[o].text.lower() in _NEGATIONS for o in parsed.linked(verb, "N")):
            return True
        before = verb - 1  # "don't just pass me the bowl": the negator before the verb's adverbs
        while before > 0 and parsed.words[before].pos == "adverb":
            before -= 1
        if before >= 0 and (parsed.words[before].text.lower() in _NEGATIONS
                            or parsed.words[before].text.lower().endswith("n't")):
            return True
    return False


def carried_by_objects(parsed: Parse, found: list[VerbPhrase], carrier_verbs: frozenset[str]) -> set[int]:
    """Indices of the verbs whose object carries another verb: the noun of a carrier verb
    ("need -O- help -Mg- drinking") or an object with a participle ("want -O- sofa -Mv- moved")."""
    out = set()
    verb_at = {v.index for v in found}
    for verb in found:
        if any(o in verb_at and parsed.words[o].pos == "verb" for o in parsed.linked(verb.index, "O") if o > verb.index):
            out.add(verb.index)  # "need -O- getting" (the parser's reading of "need help getting out")
            continue
        obj = object_of(parsed, verb.index)
        if obj is None:
            continue
        head = obj[0]
        # a participle or relative after the object ("the sofa -Mv- moved", "the plant pot -B- carried out")
        carried = [v for v in parsed.linked(head, "Mv") + parsed.linked(head, "Mg") + parsed.linked(head, "B")
                   if v > head and v in verb_at]
        helped = obj[1] in carrier_verbs and any(parsed.words[p].text.lower() in sense_params().with_words
                                                 for p in parsed.linked(head, "M") if p > head)
        if carried or helped:
            out.add(verb.index)
    return out


def help_with(parsed: Parse, table: VerbTable, carrier_verbs: frozenset[str]) -> Staged | None:
    """ "some help with my soup": the object of the "with" of a carrier noun says the category."""
    heads = dict(nouns(parsed))
    for index, lemma in heads.items():
        if lemma not in carrier_verbs:
            continue
        for prep in parsed.linked(index, "M"):
            if prep > index and parsed.words[prep].text.lower() in sense_params().with_words:
                for obj in parsed.linked(prep, "J"):
                    if obj in heads:
                        allowed, why = object_columns(parsed, obj, heads[obj], table)
                        shared = [c for c in ("feed", "move", "support") if c in allowed]
                        if shared:
                            return Staged(shared[0], None, None, (
                                f"help: {lemma!r} with {heads[obj]!r}: a task done together with the user on it",
                                f"object: {why}: it allows {', '.join(allowed)}; {shared[0]}"))
    return None


def portion(noun: str) -> str | None:
    """The WordNet synset that makes ``noun`` a portion taken by mouth, else None."""
    found = wordnet.noun_anchors(noun.split()[-1], frame_params().portions,
                                 dominant_fraction=sense_params().dominant_fraction)
    return found[0] if found else None


def physical(noun: str, dominant: bool = False) -> bool:
    """Some sense of ``noun`` (some dominant sense, with ``dominant``: a fragment has no verb to
    say which) is a physical thing (``physical_noun_lexnames``); True too for a noun WordNet
    lacks (a brand name: no evidence against it)."""
    head = noun.split()[-1]
    synsets = wordnet.reader().synsets(head.replace(" ", "_"), "n")
    if dominant:
        synsets = wordnet.dominant_senses(head, "n", sense_params().dominant_fraction)
    return not synsets or any(s.lexname() in frame_params().physical_lexnames_noun for s in synsets)


def to_mouth(parsed: Parse) -> str | None:
    """The step text when a destination word sends something to the speaker's mouth or lips."""
    heads = dict(nouns(parsed))
    speaker = sense_params().speaker
    for position, word in enumerate(parsed.words):
        if word.text.lower() not in sense_params().destination_words:
            continue
        for place in parsed.linked(position, "J"):
            if word.text.lower() in frame_params().into_words and parsed.words[place].text.lower() in speaker:
                # "ladle the broth into me": into the speaker's body is by mouth
                return f"mouth: something goes {word.text!r} the speaker ({parsed.words[place].text!r}), to be eaten or drunk; feed"
            lemma = heads.get(place) or parsed.words[place].lemma
            if wordnet.noun_anchors(lemma, frame_params().mouth, dominant_fraction=sense_params().dominant_fraction):
                return f"mouth: something goes {word.text!r} the speaker's {lemma!r}, to be eaten or drunk; feed"
    return None


def traversed(noun: str, table: VerbTable) -> bool:
    """``noun`` is a place of a column the body moves along ("stairs": walk)."""
    _, why = column_categories(noun, table)
    return any(f"{column!r}" in why for column in frame_params().traversed)


def arguments(parsed: Parse, verb: VerbPhrase, table: VerbTable) -> tuple[str, str] | None:
    """(category, step) for a physical verb no stage mapped, read by its arguments; else None."""
    from tab.stages import has_destination, has_recipient

    senses = wordnet.dominant_senses(verb.phrasal or verb.lemma, "v", sense_params().dominant_fraction) \
        or wordnet.dominant_senses(verb.lemma, "v", sense_params().dominant_fraction)
    lexnames = {s.lexname() for s in senses}
    obj = object_of(parsed, verb.index)
    if senses and lexnames <= frame_params().consumption_lexnames and (
            obj is None or "feed" in object_columns(parsed, obj[0], obj[1], table)[0]):
        return "feed", f"arguments: {verb.phrasal or verb.lemma!r} is eating or drinking ({', '.join(lexnames)}); feed"
    if not senses or senses[0].lexname() not in frame_params().physical_lexnames:
        return None
    if path_to_abstract(parsed, verb.index):
        return None  # "get me out of this contract": a figure of speech
    # the most frequent sense says what the verb does ("steer": verb.motion before verb.social)
    what = f"{verb.phrasal or verb.lemma!r} is a physical action ({senses[0].lexname()}, its most frequent sense)"
    speaker = sense_params().speaker
    moved = [o for o in parsed.linked(verb.index, "O") if o > verb.index and parsed.words[o].text.lower() in speaker]
    leant = [p for p in parsed.linked(verb.index, "MV") if p > verb.index and parsed.words[p].text.lower() in ("on", "onto")
             and any(parsed.words[o].text.lower() in set(speaker) | {"you"} for o in parsed.linked(p, "J"))]
    if leant and obj is None:  # "lean on you", "hold onto me": the user's body against the robot's
        return "support", f"arguments: {what} with the user and the robot against each other; support"
    if obj is None:  # "these boxes stacked": a participle's object is the noun it modifies
        heads = dict(nouns(parsed))
        modified = [n for n in parsed.linked(verb.index, "Mv") if n < verb.index and n in heads]
        obj = (modified[0], heads[modified[0]]) if modified else None
    if has_recipient(parsed, verb.index) or (obj is None and moved and _next_is_object(parsed, verb.index)):
        return "pass", f"arguments: {what} with the speaker as recipient; pass"
    if moved and obj is None:
        return "support", f"arguments: {what} on the speaker's body; support"
    if obj is not None and physical(obj[1]):
        if has_destination(parsed, verb.index) or verb.particle:
            return "move", f"arguments: {what} sending {obj[1]!r} to a place; move"
    return None


def _next_is_object(parsed: Parse, index: int) -> bool:
    """ "toss me the remote": a noun phrase right after the speaker (the parser may not link it)."""
    following = [w for w in parsed.words[index + 2:] if w.pos not in ("punctuation",)]
    return bool(following) and following[0].text.lower() in ("a", "an", "the", "some", "my", "your", "that", "this")


def without_negated(parsed: Parse, found: list[VerbPhrase]) -> list[VerbPhrase]:
    """The verbs with the negated ones set aside (negation stage): a negated verb with an object
    ("I can't hold the spoon", "can't stand that neighbour") is dropped; one without ("I can't
    get up") is tried last, as the body movement the user cannot make alone."""
    kept = [v for v in found if not negated(parsed, v.index)]
    last = [v for v in found if v not in kept and not [o for o in parsed.linked(v.index, "O") if o > v.index]]
    return kept + last


def object_check(parsed: Parse, verb: VerbPhrase, category: str,
                 object_categories: frozenset[str]) -> tuple[str, str] | None:
    """The portion and physical stages on a verb's object: (new category, step), else None."""
    obj = object_of(parsed, verb.index)
    if obj is None:  # the parser may tag an object noun otherwise ("a minute.n-u"?): any O-linked word
        heads = [o for o in parsed.linked(verb.index, "O") if o > verb.index and parsed.words[o].pos != "verb"
                 and parsed.words[o].text.lower() not in _PRONOUNS]
        obj = (heads[0], wordnet.lemma(parsed.words[heads[0]].text, "n")) if heads else None
    if category not in object_categories or obj is None:
        return None
    if category != "feed" and (found := portion(obj[1])) is not None:
        return "feed", f"portion: {obj[1]!r} is a portion taken by mouth (WordNet {found}); feed"
    gerund = parsed.words[obj[0]].text.lower().endswith("ing") and wordnet.is_verb(wordnet.lemma(obj[1], "v"))
    if not physical(obj[1]) and not (gerund and physical_path(parsed, verb.index, verb.particle)):
        # a gerund named for its act ("the recycling") sent along a path to a physical place is a thing
        return "unclassified", (f"physical: {obj[1]!r} is no physical thing (no WordNet sense of it in "
                                f"physical_noun_lexnames): nothing to {category}; rejected")
    return None


def particle_object(parsed: Parse, verb: VerbPhrase) -> bool:
    """The verb's particle is followed by a physical noun phrase ("pass over the tissues"): the
    particle is a preposition of the object's way, the verb keeps its own sense."""
    at = [i for i in range(verb.index + 1, len(parsed.words)) if parsed.words[i].text.lower() == verb.particle]
    if not at or at[0] + 1 >= len(parsed.words):
        return False
    heads = dict(nouns(parsed))
    objects = [o for o in parsed.linked(at[0], "J") if o > at[0] and o in heads]
    return any(physical(heads[o]) for o in objects) or (
        parsed.words[at[0] + 1].text.lower() in ("the", "a", "an", "my", "your", "some", "this", "that", "these")
        and any(i in heads and physical(heads[i]) for i in range(at[0] + 2, min(at[0] + 5, len(parsed.words)))))


def path_to_abstract(parsed: Parse, index: int) -> bool:
    """A path or destination word of the verb's clause leads to a noun that is no physical thing
    ("on to the news", "out of this contract"): the movement is a figure of speech."""
    params = sense_params()
    for position in range(index + 1, len(parsed.words)):
        if parsed.words[position].pos == "verb" and position != index:
            break
        if parsed.words[position].text.lower() in params.path_words | params.destination_words:
            # "out of this contract": the noun hangs from the "of" after the path word
            ofs = [position + 1] if position + 1 < len(parsed.words) and parsed.words[position + 1].text.lower() == "of" else []
            for place in [p for at in [position, *ofs] for p in parsed.linked(at, "J")]:
                if place > position and parsed.words[place].text.lower() not in _PRONOUNS \
                        and not physical(wordnet.lemma(parsed.words[place].text, "n")):  # "to me": a person
                    return True
    return False


def addressed_first(parsed: Parse, found: list[VerbPhrase]) -> list[VerbPhrase]:
    """The verbs ``addressed`` to the robot ("could you bring it to me?") before the others, and
    those of a subordinate clause ("when you get a chance", "while I climb them") last: in a
    long sentence the first carry the request, the others tell its circumstances."""
    asked = [v for v in found if addressed(parsed, v.index)]
    subordinate = [v for v in found if v not in asked and in_subordinate_clause(parsed, v.index)]
    return asked + [v for v in found if v not in asked and v not in subordinate] + subordinate


def addressed(parsed: Parse, index: int) -> bool:
    """The verb's subject, or its governing modal's, is the addressee: linked ("you -S- bring"),
    or the "you" right after the modal of a question ("could you hold onto me": the parser may
    leave it unlinked); a verb joined by "and" to such a verb is addressed too ("could you be a
    dear and put ..."). Never a verb of a subordinate clause ("when you get a chance")."""
    if in_subordinate_clause(parsed, index):
        return False
    heads = [index] + [c for c, label, right in parsed.links if right == index and label.startswith("VJr")]
    modals = sense_params().request_modals
    for head in heads:
        for g in governors(parsed, head):
            if any(parsed.words[o].text.lower() == "you" for o in parsed.linked(g, "S")):
                return True
            if g != index and parsed.words[g].text.lower() in modals and g + 1 < len(parsed.words) \
                    and parsed.words[g + 1].text.lower() == "you":
                return True
    return False


def in_subordinate_clause(parsed: Parse, index: int) -> bool:
    """The verb heads a clause a subordinating conjunction opens ("when -CV- get", "while -CV-
    climb", "before -CV- goes"): it tells when or why, not what is asked."""
    # the clause's auxiliary may carry the link ("now that -CV- I'm sitting up": 'm -O/P- sitting)
    heads = [index] + [left for left, label, right in parsed.links if right == index and left < index
                       and label.startswith(("P", "I", "O")) and parsed.words[left].lemma in _AUXILIARIES]
    return any(right in heads and label.startswith("CV") and left < right for left, label, right in parsed.links)


_AUXILIARIES = frozenset({"be", "'m", "'re", "'s", "have", "'ve", "do"})  # closed class


def physical_path(parsed: Parse, index: int, particle: str | None = None) -> bool:
    """A path or destination word after the verb (not its own particle), before the next verb,
    leads to a physical thing ("step down from the curb"; not "turn on the lights")."""
    params = sense_params()
    for position in range(index + 1, len(parsed.words)):
        if parsed.words[position].pos == "verb":
            break
        if particle is not None and parsed.words[position].text.lower() == particle:
            particle = None  # the first occurrence is the particle itself
            continue
        if parsed.words[position].text.lower() in params.path_words | params.destination_words:
            places = parsed.linked(position, "J") + parsed.linked(position, "_I")  # "to bed": an idiom
            if any(p > position and parsed.words[p].text.lower() not in _PRONOUNS
                   and physical(wordnet.lemma(parsed.words[p].text, "n")) for p in places):
                return True
    return False


def told_about(parsed: Parse, verb: VerbPhrase) -> str | None:
    """Why the verb is no task asked for, else None: its subject is a third party ("that film
    moved me", "the box belongs in the garage", "before it goes cold": only the addressee,
    implicit in an imperative, or the speaker asks), or it is a passive after "be" ("I'm fed
    up": a state)."""
    own = set(sense_params().speaker) | {"you"}
    # the verb's governors, and the auxiliary of a progressive or passive ("are -Pg- shaking")
    auxiliaries = [left for left, label, right in parsed.links if right == verb.index and (label.startswith("P") or (
        label.startswith("O") and left < right and parsed.words[left].lemma in _AUXILIARIES))]  # "are -O- shaking"
    for g in [*governors(parsed, verb.index), *auxiliaries]:
        for subject in parsed.linked(g, "S"):
            if subject < g and not comma_between(parsed, subject, g) and not _object_of_a_verb(parsed, subject) and parsed.words[subject].text.lower() not in own and parsed.words[subject].lemma not in own:
                return f"{verb.lemma!r} has the subject {parsed.words[subject].text!r}, not the robot or the speaker"
    for g in governors(parsed, verb.index):
        word = parsed.words[g]
        if word.pos == "verb" and word.lemma == "do" and not negated(parsed, g) \
                and any(s > g for s in parsed.linked(g, "SI")) and g != verb.index:
            # "did I eat ...?", "do you know ...?": do-support asks for information, not a task
            return f"{verb.lemma!r} is asked about in a question with {word.text!r}: information, no request"
    for left, label, right in parsed.links:
        if right == verb.index and left < right and label.startswith(("IV", "I")) \
                and parsed.words[left].text.lower() in _WH_WORDS:
            return f"{verb.lemma!r} is in a question clause after {parsed.words[left].text!r} (\"how to ...\"): no request"
    for left, label, right in parsed.links:
        if right == verb.index and label.startswith("Pv") and parsed.words[left].lemma in ("be", "'m", "'re", "'s"):
            return f"{verb.lemma!r} is a passive after {parsed.words[left].text!r}: a state"
        if left == verb.index and label.startswith("Pa") and verb.particle is None:
            # a linking verb with an adjective complement ("I get dizzy", "it goes cold", "I feel sick")
            return f"{verb.lemma!r} links its subject to the adjective {parsed.words[right].text!r}: a state"
    if _to_addressee(parsed, verb.index):
        return f"{verb.lemma!r} sends its object to the addressee (\"to you\"): the robot is not asked to give"
    return None


def _object_of_a_verb(parsed: Parse, index: int) -> bool:
    """The word, or the compound it ends ("the plant pot"), is the object of a verb before it: a
    subject of a complement ("I'd like the plant pot carried out"), not of a statement."""
    start = index
    while start > 0 and any(left == start - 1 for left, label, right in parsed.links
                            if right == start and label.startswith(("AN", "R"))):
        start -= 1  # back over the compound's modifiers
    return any(left < start and label.startswith("O") and right in (start, index)
               for left, label, right in parsed.links)


def comma_between(parsed: Parse, left: int, right: int) -> bool:
    """A comma lies between the two words: English puts none between a subject and its verb
    ("After breakfast, take me out": the parser's "breakfast -S- take" is no subject)."""
    return any(parsed.words[i].text == "," for i in range(left + 1, right))


def _to_addressee(parsed: Parse, index: int) -> bool:
    """ "hand it to you", "shall I pass the salt to you": the verb has an object and a "to" of its
    clause (before the next verb) whose object is "you"."""
    if not [o for o in parsed.linked(index, "O") if o > index]:
        return False
    for position in range(index + 1, len(parsed.words)):
        if parsed.words[position].pos == "verb" or parsed.words[position].text in (",", ";"):
            return False
        if parsed.words[position].text.lower() == "to" and any(
                parsed.words[o].text.lower() == "you" for o in parsed.linked(position, "J") if o > position):
            return True
    return False


def without_statements(parsed: Parse, found: list[VerbPhrase]) -> list[VerbPhrase]:
    """The verbs with those ``told_about`` sets aside (statement stage), and a path word the
    parser tagged a verb at the head of the sentence ("Down.v the stairs, please": to drink
    down): a fragment naming a path, read by the fragment stage."""
    places = sense_params().path_words
    return [v for v in found if told_about(parsed, v) is None
            and not (v.index == 0 and parsed.words[0].text.lower() in places)]
