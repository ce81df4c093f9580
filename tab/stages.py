"""The classifier's stages after the thesis's Table 3.1 cosine (``tab/classify.py``).

Each reads the Link Grammar linkage and WordNet, never a list of example words:

* **desire** -- a desire or permission construction around an object ("I'd like a mug",
  "may I have the soup", "can I get a can"): the speaker is the subject (an ``S`` link, or
  ``SI`` in a question) of the verb or of the modal that governs it (an ``I`` link), and the
  verb has a sense at or below ``desire_senses`` (or one of ``acquire_senses`` under a modal);
  the category is what the object allows of pass and feed (``object_columns``).
* **wordnet** -- a verb the table lacks, mapped from its dominant senses only (rejection by
  sense distance, ``wordnet.nearest_sense``); self-motion senses (travel, change posture) count
  for the support task when the verb moves the body, not an object.
* **recipient** -- a mapped verb with the speaker as recipient ("grab me a can", "... for
  me") gives: pass.
* **object** -- the object noun's column of Table 3.1 (eq. 3.1's nouns, reached through
  WordNet anchors in ``tab/data/senses.yaml``) names the categories it collocates with; a
  mapped verb's category the object does not allow gives way to the one it does.
* **speech** -- a verb of communication or cognition (WordNet lexicographer file) governing
  an infinitive whose doer is the speaker ("remind me to take my pills"): the robot is asked
  to say something, the user to do the task; none of the four (unclassified).
* **frame** -- no content verb, but "help me" with a path ("help me up the stairs", "into
  bed": support) or with an object ("help me with my meal": the object's category).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from core.errors import LanguageDataError
from tab import wordnet
from tab.lexicon import DATA_DIR, VerbTable, load_data
from tab.parse import Parse, VerbPhrase, nouns


@dataclass(frozen=True)
class SenseParams:
    """``tab/data/senses.yaml`` (documented there)."""

    dominant_fraction: float
    self_motion: dict[str, str]
    desire: frozenset[str]
    acquire: frozenset[str]
    desire_max_depth: int
    speaker: frozenset[str]
    path_words: frozenset[str]
    destination_words: frozenset[str]
    with_words: frozenset[str]
    request_modals: frozenset[str]
    anchors: tuple[tuple[str, str], ...]  # synset -> Table 3.1 noun
    speech_lexnames: frozenset[str] = frozenset()
    speaker_place: frozenset[str] = frozenset()
    source_words: frozenset[str] = frozenset()


@lru_cache(maxsize=1)
def sense_params() -> SenseParams:
    data = load_data("senses.yaml")
    try:
        anchors = tuple((str(s), str(noun)) for noun, synsets in data["noun_anchors"].items() for s in synsets)
        return SenseParams(float(data["dominant_sense_fraction"]),
                           {str(k): str(v) for k, v in data["self_motion_senses"].items()},
                           frozenset(data["desire_senses"]), frozenset(data["acquire_senses"]),
                           int(data["desire_max_depth"]), frozenset(data["speaker_words"]),
                           frozenset(data["path_words"]), frozenset(data["destination_words"]),
                           frozenset(data["with_words"]),
                           frozenset(str(m) for m in data["request_modals"]), anchors,
                           frozenset(str(n) for n in data["speech_act_lexnames"]),
                           frozenset(data["speaker_place_words"]), frozenset(data["source_words"]))
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise LanguageDataError(f"{DATA_DIR / 'senses.yaml'}: missing or malformed field: {exc}") from exc


# -- the linkage ---------------------------------------------------------------------------
def governors(parsed: Parse, index: int) -> list[int]:
    """``index`` and the modals/auxiliaries above it by ``I`` links ("'d -I- like", "may -I- have"),
    or right before it but for its adverbs ("'d really like": the parser may attach the modal
    elsewhere when a comma follows)."""
    out, todo = [index], [index]
    before = index - 1
    adverbs = set(parsed.linked(index, "E"))
    while before >= 0 and before in adverbs:
        before -= 1
    if before >= 0 and parsed.words[before].text.lower() in sense_params().request_modals:
        out.append(before)
        todo.append(before)
    while todo:
        current = todo.pop()
        for left, label, right in parsed.links:
            if right == current and label.startswith("I") and left < right and left not in out:
                out.append(left)
                todo.append(left)
    return out


def speaker_subject(parsed: Parse, index: int) -> bool:
    """The speaker ("I", "we") is the subject of the verb at ``index`` or of a modal governing it."""
    speaker = sense_params().speaker
    for verb in governors(parsed, index):
        for other in parsed.linked(verb, "S"):
            if parsed.words[other].text.lower() in speaker:
                return True
    return False


def under_modal(parsed: Parse, index: int) -> bool:
    modals = sense_params().request_modals
    return any(parsed.words[g].text.lower() in modals for g in governors(parsed, index) if g != index)


def object_of(parsed: Parse, index: int) -> tuple[int, str] | None:
    """(head index, lemma) of the verb's direct object: the noun an ``O`` link joins to it after it."""
    heads = dict(nouns(parsed))
    speaker = sense_params().speaker
    for left, label, right in parsed.links:
        if left == index and label.startswith("O") and right > index and right in heads \
                and parsed.words[right].text.lower() not in speaker:
            return right, heads[right]
    return unlinked_object(parsed, index)


_DETERMINERS = frozenset("the a an my your his her our their this that these those some".split())  # closed class


def unlinked_object(parsed: Parse, index: int) -> tuple[int, str] | None:
    """(index, noun lemma) of a noun phrase right after the verb that the parser left unlinked
    ("scoot the ottoman over": "the" and "ottoman" link to nothing): a determiner, then a word
    WordNet has as a physical noun; else None."""
    from tab.frames import physical

    at = index + 1
    if at + 1 >= len(parsed.words) or parsed.words[at].text.lower() not in _DETERMINERS:
        return None
    linked = {i for left, _, right in parsed.links for i in (left, right)}
    noun = wordnet.lemma(parsed.words[at + 1].text, "n")
    if at in linked or at + 1 in linked or not wordnet.reader().synsets(noun, "n") or not physical(noun):
        return None
    return at + 1, noun


def content_of(parsed: Parse, head: int) -> str | None:
    """Y of "X of Y" for the noun X at ``head`` ("a spoonful of porridge" -> "porridge")."""
    heads = dict(nouns(parsed))
    for left, label, right in parsed.links:
        if left == head and label.startswith(("OF", "M")) and parsed.words[right].text.lower() == "of":
            for other in parsed.linked(right, "J"):
                if other > right and other in heads:
                    return heads[other]
    return None


def has_recipient(parsed: Parse, index: int) -> bool:
    """The speaker receives: "V me NP" (the pronoun right after the verb, an object noun after
    it) or "V NP to/for me" (a "to"/"for" of the verb's clause whose object is the speaker)."""
    speaker = sense_params().speaker
    nxt = index + 1
    if nxt < len(parsed.words) and parsed.words[nxt].text.lower() in speaker and object_of(parsed, index):
        return True
    for position in range(index + 1, len(parsed.words)):
        if parsed.words[position].pos == "verb":
            break  # the next verb's clause
        if parsed.words[position].text.lower() in ("to", "for"):
            if any(parsed.words[o].text.lower() in speaker for o in parsed.linked(position, "J")):
                return True
    return False


def has_destination(parsed: Parse, index: int) -> bool:
    """The verb's clause sends its object to a place ("put the mug on the shelf"): a destination
    preposition after the verb, before the next verb, whose object is not the speaker."""
    params = sense_params()
    for position in range(index + 1, len(parsed.words)):
        if parsed.words[position].pos == "verb":
            break
        if parsed.words[position].text.lower() in params.destination_words:
            if not any(parsed.words[o].text.lower() in params.speaker for o in parsed.linked(position, "J")):
                return True
    return False


# -- the object's column of Table 3.1 --------------------------------------------------------
def column_categories(noun: str, table: VerbTable) -> tuple[tuple[str, ...], str]:
    """The categories whose keyword collocates with ``noun`` in Table 3.1, and why: the noun is
    one of eq. 3.1's nouns, or WordNet puts its most frequent sense under an anchor of one."""
    head = noun.split()[-1]
    column, why = None, ""
    if head in table.nouns:
        column, why = head, f"{head!r} is a noun of Table 3.1"
    else:
        found = wordnet.noun_anchors(head, sense_params().anchors, dominant_fraction=sense_params().dominant_fraction)
        if found:
            column, why = found[1], f"WordNet puts {head!r} under {found[0]}, like {found[1]!r} of Table 3.1"
    if column is None:
        return (), ""
    j = table.nouns.index(column)
    return tuple(c for c, keyword in table.categories.items() if table.vectors[keyword][j]), why


def object_columns(parsed: Parse, head: int, lemma: str, table: VerbTable) -> tuple[tuple[str, ...], str]:
    """The categories the object at ``head`` allows: its own column, else that of Y in "X of Y"."""
    allowed, why = column_categories(lemma, table)
    if not allowed:
        content = content_of(parsed, head)
        if content:
            allowed, why = column_categories(content, table)
    return allowed, why


# -- the stages ----------------------------------------------------------------------------
@dataclass(frozen=True)
class Staged:
    category: str
    verb: str | None
    mapped_from: str | None
    steps: tuple[str, ...]


def desire(parsed: Parse, found: list[VerbPhrase], carrying: set[int], table: VerbTable) -> Staged | None:
    """The desire/permission stage (module docstring), or None when no such construction."""
    params = sense_params()
    for verb in found:
        if verb.index in carrying or not speaker_subject(parsed, verb.index):
            continue
        obj = object_of(parsed, verb.index)
        if obj is None:
            continue
        sense = wordnet.has_sense_within(verb.lemma, params.desire, max_depth=params.desire_max_depth,
                                         dominant_fraction=params.dominant_fraction)
        how = f"a desire sense ({sense})"
        if sense is None and under_modal(parsed, verb.index):
            sense = wordnet.has_sense_within(verb.lemma, params.acquire, max_depth=0,
                                             dominant_fraction=params.dominant_fraction)
            how = f"a liking or acquiring sense ({sense}) under a modal"
        if sense is None:
            continue
        from tab.frames import portion
        from tab.roles import addressee_part, container_of, physical_first

        if (leant := addressee_part(parsed, verb)) is not None:  # "I need your arm"
            return Staged("support", None, verb.lemma, (
                f"desire: the speaker is the subject of {verb.lemma!r}, to which WordNet gives {how}", leant))
        obj = container_of(parsed, obj[0]) or obj  # "a cup of coffee": the cup is handed over
        if not physical_first(obj[1]) and not portion(obj[1]):
            continue  # "I'd love a chat": no thing to be given
        allowed, why = object_columns(parsed, obj[0], obj[1], table)
        category = "feed" if "feed" in allowed else "pass"
        told = f"{why}: it allows {', '.join(allowed)}" if allowed else "the object names no column of Table 3.1"
        return Staged(category, None, verb.lemma, (
            f"desire: the speaker is the subject of {verb.lemma!r}, to which WordNet gives {how}, with the object {obj[1]!r}: "
            f"a request to be given it",
            f"object: {told}; {category}"))
    return None


def speech_act(parsed: Parse, found: list[VerbPhrase]) -> str | None:
    """The speech stage (module docstring): the step text when a verb whose dominant senses are
    all in ``speech_act_lexnames`` has a person as object and governs an infinitive
    ("remind -O- me", "remind -I/TO- to -I- take", "tell him to leave the parcel"), else None.
    Not a verb with a subject of its own before it ("the doctor told me to keep drinking"):
    that tells what was said, it asks nothing."""
    from tab.roles import person

    params = sense_params()
    for verb in found:
        if any(s < verb.index for s in parsed.linked(verb.index, "S")):
            continue
        told = [o for o in parsed.linked(verb.index, "O") if o > verb.index and person(parsed.words[o].text)]
        done = [r for left, label, r in parsed.links if left == verb.index and label.startswith("I") and r > verb.index
                and parsed.words[r].pos == "verb"]
        if not told or not done:
            continue
        senses = wordnet.dominant_senses(verb.lemma, "v", params.dominant_fraction)
        if senses and all(s.lexname() in params.speech_lexnames for s in senses):
            files = ", ".join(sorted({s.lexname() for s in senses}))
            return (f"speech: {verb.lemma!r} ({senses[0].name()}, {files}) has a person as object and governs "
                    f"{parsed.words[done[0]].lemma!r}: that person is to do that, the robot only to "
                    f"{verb.lemma}; none of the four tasks")
    return None


def speaker_moved(parsed: Parse, verb: VerbPhrase, table_verb: str, table: VerbTable) -> str | None:
    """A verb of the move row whose direct object is the speaker ("take me to the bathroom"):
    the user's body is what moves, the support task; the step text, else None. Not when its path
    leads to something that is no place ("bring me up to date on the news": a figure of speech)."""
    from tab.frames import path_to_abstract

    keyword = table.categories.get("move")
    if keyword is None or table.vectors.get(table_verb) != table.vectors[keyword] \
            or path_to_abstract(parsed, verb.index) or has_recipient(parsed, verb.index):
        return None  # "pour me a cup of tea": the speaker receives the cup
    speaker = sense_params().speaker
    for left, label, right in parsed.links:
        if left == verb.index and label.startswith("O") and parsed.words[right].text.lower() in speaker:
            return f"object: the speaker is what {verb.lemma!r} moves (the user's body); support"
    return None


def motion_allowed(parsed: Parse, verb: VerbPhrase, table: VerbTable) -> bool:
    """The verb may move the user's body: no object, or a place the body moves along ("climb the
    stairs": ``traversed_columns``; "scoot the ottoman over" moves the ottoman); and no path to
    something that is no place ("move on to the news", "get me out of this contract")."""
    from tab.frames import path_to_abstract, traversed

    obj = object_of(parsed, verb.index)
    return (obj is None or traversed(obj[1], table)) and not path_to_abstract(parsed, verb.index)


def after_mapping(parsed: Parse, verb: VerbPhrase, category: str, mapped: str,
                  table: VerbTable, scores: dict[str, float]) -> tuple[str, list[str]]:
    """The recipient and object stages on a WordNet-mapped verb: (category, steps)."""
    steps = []
    if category != "pass" and has_recipient(parsed, verb.index):
        steps.append(f"recipient: the speaker receives what {verb.lemma!r} moves; pass")
        return "pass", steps
    obj = object_of(parsed, verb.index)
    if obj is not None and not has_destination(parsed, verb.index):
        allowed, why = object_columns(parsed, obj[0], obj[1], table)
        # the verb moves its object, not the user: the object cannot make it a support task
        targets = [c for c in allowed if c != "support"]
        if targets and category not in allowed:
            best = max(targets, key=lambda c: (scores.get(c, 0.0), -list(table.categories).index(c)))
            steps.append(f"object: {why}: it allows {', '.join(allowed)}, not {category} ({mapped!r}); {best}")
            return best, steps
    return category, steps


def path_to_support(parsed: Parse, verb: VerbPhrase, table: VerbTable) -> str | None:
    """The speaker, moving nothing, goes along a path to a physical place ("help me get into the
    chair": me -S- get -P/MV- into -J- chair; "help me move to the sofa"): the step text, else None."""
    from tab.roles import has_object, physical_place

    params = sense_params()
    if not speaker_subject(parsed, verb.index) or has_object(parsed, verb):
        return None
    heads = dict(nouns(parsed))
    for left, label, right in parsed.links:
        if left == verb.index and label.startswith(("P", "MV")) and parsed.words[right].text.lower() in params.path_words:
            for place in parsed.linked(right, "J"):
                if place in heads and place > right and physical_place(heads[place]):
                    return (f"path: the speaker {verb.lemma!r} {parsed.words[right].text!r} the {heads[place]!r} "
                            f"with nothing else moved: the user's body goes there; support")
    return None


def help_frame(parsed: Parse, carrier_indices: list[int], table: VerbTable) -> Staged | None:
    """ "help me up the stairs" / "help me into bed" (support); "help me with my meal" (the object)."""
    from tab.roles import person

    params = sense_params()
    words = parsed.words
    for index in carrier_indices:
        nxt = index + 1
        if nxt + 1 < len(words) and words[nxt].text.lower() in _DETERMINERS and person(words[nxt + 1].text):
            nxt += 1  # "help my grandmother into the chair"
        if nxt + 1 >= len(words) or not person(words[nxt].text) \
                or index in parsed.linked(nxt, "S"):  # "shall I pass ...": the speaker is the subject
            continue
        word = words[nxt + 1].text.lower()
        if word in params.path_words and not any(words[r].pos == "verb" and r > nxt + 1
                                                     for r in parsed.linked(nxt + 1, "I")):
            # not the "to" of an infinitive ("tell him to leave the parcel")
            return Staged("support", None, words[index].lemma, (
                f"frame: {words[index].lemma!r} {words[nxt].text!r} {word!r}: the user is moved along a path; support",))
        heads = dict(nouns(parsed))
        if word in params.with_words:  # "help me with my meal"
            objects = [(i, heads[i]) for i in parsed.linked(nxt + 1, "J") if i in heads]
            how = f"with {{}}"
        else:  # "help me have my breakfast", "help me finish my soup": the carried verb's object
            carried = [r for left, label, r in parsed.links if left == index and label.startswith("I") and r > nxt]
            objects = [o for verb in carried for o in [object_of(parsed, verb)] if o]
            how = f"{word!r} {{}}"
        if not objects:
            continue
        allowed, why = object_columns(parsed, objects[0][0], objects[0][1], table)
        # a task done with the user on the object: handing it over (pass) is not one
        shared = [c for c in ("feed", "move", "support") if c in allowed]
        if shared:
            return Staged(shared[0], None, words[index].lemma, (
                f"frame: {words[index].lemma!r} {words[nxt].text!r} {how.format(repr(objects[0][1]))}: a task "
                f"done together with the user on the object",
                f"object: {why}: it allows {', '.join(allowed)}; {shared[0]}"))
    return None


def has_noun(parsed: Parse) -> bool:
    return bool(nouns(parsed))
