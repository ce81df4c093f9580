"""Who and what a command's words stand for (issue 31, fourth round, from development set B's
misses): the person helped, the thing a desire asks for, the speaker's place as the goal of a
moved thing, an animal as the one fed or walked, a thing held for a purpose. Read from the Link
Grammar linkage and WordNet (``tab/data/senses.yaml``); used by ``tab/classify.py``,
``tab/stages.py`` and ``tab/fragments.py``.
"""

from __future__ import annotations

from tab import wordnet
from tab.frames import frame_params, in_subordinate_clause, physical
from tab.parse import Parse, VerbPhrase, nouns, verbs
from tab.lexicon import VerbTable
from tab.stages import Staged, object_columns, object_of, sense_params, speaker_subject, under_modal


_CARE_CATEGORIES = ("feed", "support")  # the tasks done to the user's own body


def animal_patient(parsed: Parse, verb: VerbPhrase, category: str) -> str | None:
    """The one fed or supported is an animal ("feed the dog", "walk the puppy": WordNet's
    dominant sense in noun.animal): tending a pet is none of the four tasks, which serve a
    person; the step text, else None."""
    obj = object_of(parsed, verb.index)
    speaker = sense_params().speaker
    if category not in _CARE_CATEGORIES or obj is None or any(
            parsed.words[o].text.lower() in speaker for o in parsed.linked(verb.index, "O")):
        return None  # "feed me the fish": the speaker is fed
    senses = wordnet.dominant_senses(obj[1].split()[-1], "n", sense_params().dominant_fraction)
    if senses and senses[0].lexname() == "noun.animal" and not any(s.lexname() == "noun.food" for s in senses):
        return (f"patient: {obj[1]!r} is an animal ({senses[0].name()}): {category} serves a person, "
                f"tending a pet is none of the four tasks; rejected")
    return None


def purpose_of_held_thing(parsed: Parse, verb: VerbPhrase) -> str | None:
    """A support verb whose object is a lifeless thing ("hold up the straw"): Table 3.1's support
    row collocates with the body's postures only, so the thing is held for the purpose a
    subordinate clause names; eating or drinking there ("so I can sip my juice": WordNet
    verb.consumption) makes it feed. The step text, else None."""
    obj = object_of(parsed, verb.index)
    if obj is None or not physical_first(obj[1]):
        return None
    senses = wordnet.dominant_senses(obj[1].split()[-1], "n", sense_params().dominant_fraction)
    if senses and senses[0].lexname() in _LIVING | {"noun.body"}:
        return None  # "hold up my arm", "support my husband": a body supported
    for later in verbs(parsed):
        lexnames = {s.lexname() for s in wordnet.dominant_senses(later.lemma, "v", sense_params().dominant_fraction)}
        purpose = in_subordinate_clause(parsed, later.index) or any(  # "so (that) I can eat": a purpose clause
            parsed.words[i].text.lower() == "so" for i in range(verb.index + 1, later.index))
        if later.index > verb.index and purpose and lexnames \
                and lexnames <= frame_params().consumption_lexnames:
            return (f"purpose: {obj[1]!r} is a thing, not the user's body, held so that the user can "
                    f"{later.lemma!r} (verb.consumption); feed")
    return None


def has_object(parsed: Parse, verb: VerbPhrase) -> bool:
    """The verb has an object that is not the speaker: a noun, or a pronoun ("bring it here")."""
    speaker = sense_params().speaker
    return object_of(parsed, verb.index) is not None or any(
        o > verb.index and parsed.words[o].text.lower() not in speaker for o in parsed.linked(verb.index, "O"))


def physical_first(noun: str) -> bool:
    """Some sense of ``noun`` (of the compound whole when WordNet has it: "hearing aid") is a
    lifeless physical thing, or WordNet lacks the noun: what a desire can ask to be handed ("I'd
    love a chat": a conversation, or a bird; "the newspaper": a publication, and the paper)."""
    whole = noun.replace(" ", "_")
    word = whole if wordnet.reader().synsets(whole, "n") else noun.split()[-1]
    synsets = wordnet.reader().synsets(word, "n")
    things = frame_params().physical_lexnames_noun - _LIVING
    return not synsets or any(s.lexname() in things for s in synsets)


_LIVING = frozenset({"noun.animal", "noun.person", "noun.plant"})


def container_of(parsed: Parse, head: int) -> tuple[int, str] | None:
    """(index, lemma) of the measure noun the parser made a determiner of the noun at ``head``
    ("a cup -D- of coffee": the cup, with what it holds), else None."""
    heads = dict(nouns(parsed))
    for left in parsed.linked(head, "D"):
        if left < head and left in heads:
            return left, heads[left]
    return None


def goal_is_speaker(parsed: Parse, index: int) -> str | None:
    """The words that make the speaker's place the goal of the verb's clause ("over here", "to
    me"; ``speaker_place_words``, a path word whose object is the speaker), before the next verb;
    else None. Not "for me": whom the task serves, not where the thing goes."""
    params = sense_params()
    goals = (params.path_words | params.destination_words) - params.source_words - {"for"}
    for position in range(index + 1, len(parsed.words)):
        word = parsed.words[position]
        if position != index + 1 and word.pos == "verb" or word.text in (",", ";"):
            break
        text = word.text.lower()
        if text in params.speaker_place:
            return text
        if text in goals and any(parsed.words[o].text.lower() in params.speaker for o in parsed.linked(position, "J")
                                 if o > position):
            return f"{text} {parsed.words[parsed.linked(position, 'J')[-1]].text}"
    return None


def final_goal_is_speaker(parsed: Parse, index: int) -> str | None:
    """``goal_is_speaker`` for the verb, or for a verb joined to it by "and" after it ("pick up my
    book and hand it to me": where the thing ends is the last verb's goal)."""
    if (goal := goal_is_speaker(parsed, index)) is not None:
        return goal
    for conjunction in parsed.linked(index, "VJl"):
        for later in parsed.linked(conjunction, "VJr"):
            if later > index and (goal := goal_is_speaker(parsed, later)) is not None:
                return f"{goal} (after {parsed.words[later].text!r})"
    return None


_THIRD_PERSONS = frozenset("him her them".split())  # closed class: the object pronouns of persons


def person(word: str) -> bool:
    """The word names a person the robot may help: the speaker, an object pronoun ("help him
    with his dinner"), or a noun with a dominant WordNet sense in noun.person ("help Grandad
    onto the bed"); not an animal ("feed the cat" tends a pet)."""
    text = word.lower()
    if text in sense_params().speaker or text in _THIRD_PERSONS:
        return True
    senses = wordnet.dominant_senses(wordnet.lemma(text, "n"), "n", sense_params().dominant_fraction)
    return any(s.lexname() == "noun.person" for s in senses)


def physical_place(noun: str) -> bool:
    """A physical thing that is no person or animal: a place a body can go to."""
    senses = wordnet.dominant_senses(noun.split()[-1], "n", sense_params().dominant_fraction)
    return physical(noun) and not (senses and senses[0].lexname() in ("noun.person", "noun.animal"))


def asked_for_with_for(parsed: Parse, found: list[VerbPhrase], table: VerbTable) -> Staged | None:
    """ "Could I trouble you for a cup of tea?", "can I ask you for the salt": the speaker, under a
    modal, does something to the addressee "for" a thing: the construction asks for the thing,
    whatever the verb; pass, or feed when the thing's column allows feed (as the desire stage)."""
    heads = dict(nouns(parsed))
    for verb in found:
        if not (speaker_subject(parsed, verb.index) and under_modal(parsed, verb.index)):
            continue
        if not any(parsed.words[o].text.lower() == "you" for o in parsed.linked(verb.index, "O")):
            continue
        for prep in parsed.linked(verb.index, "MV"):
            if prep > verb.index and parsed.words[prep].text.lower() == "for":
                for obj in parsed.linked(prep, "J"):
                    if obj in heads and physical(heads[obj]):
                        allowed, why = object_columns(parsed, obj, heads[obj], table)
                        category = "feed" if "feed" in allowed else "pass"
                        told = f"{why}: it allows {', '.join(allowed)}" if allowed else "it names no column of Table 3.1"
                        return Staged(category, None, None, (
                            f"desire: the speaker asks, under a modal, to {verb.lemma!r} the addressee for "
                            f"{heads[obj]!r}: a request to be given it", f"object: {told}; {category}"))
    return None


def addressee_part(parsed: Parse, verb: VerbPhrase) -> str | None:
    """ "give me your arm": the object is a part of the addressee's body (WordNet noun.body with
    "your"): the user is supported by the robot's arm, the support task; the step text, else None."""
    obj = object_of(parsed, verb.index)
    if obj is None or not any(parsed.words[d].text.lower() == "your" for d in parsed.linked(obj[0], "D")):
        return None
    senses = wordnet.dominant_senses(obj[1].split()[-1], "n", sense_params().dominant_fraction)
    if senses and senses[0].lexname() == "noun.body":
        return f"object: {obj[1]!r} is a part of the addressee's body ({senses[0].name()}): support by it; support"
    return None


def lent_body_part(parsed: Parse, verb: VerbPhrase, table: VerbTable) -> tuple[str, str] | None:
    """ "give me a hand with these boxes": an indefinite part of the body (WordNet noun.body) is
    no thing handed over but help lent; the object of its "with" says the task (as "help with
    X"), none that names one leaves the command unclassified. (category, step), else None."""
    obj = object_of(parsed, verb.index)
    if obj is None or not any(parsed.words[d].text.lower() in ("a", "an") for d in parsed.linked(obj[0], "D")):
        return None
    senses = wordnet.dominant_senses(obj[1].split()[-1], "n", sense_params().dominant_fraction)
    if not senses or senses[0].lexname() != "noun.body":
        return None
    heads = dict(nouns(parsed))
    withs = [p for p in parsed.linked(obj[0], "M") + parsed.linked(verb.index, "MV")
             if p > obj[0] and parsed.words[p].text.lower() in sense_params().with_words]
    lent = f"help: {verb.lemma!r} {obj[1]!r} is help lent, not a thing handed over ({senses[0].name()})"
    for prep in withs:
        for thing in (t for t in parsed.linked(prep, "J") if t in heads and physical(heads[t])):
            allowed, why = object_columns(parsed, thing, heads[thing], table)
            shared = [c for c in ("feed", "move", "support") if c in allowed]
            if shared:
                return shared[0], f"{lent}; object: with {heads[thing]!r}: {why}: it allows {', '.join(allowed)}; {shared[0]}"
    return "unclassified", f"{lent}, with nothing it names for the robot to do; rejected"


_MEANWHILE = frozenset({"as", "while", "whilst"})  # closed class: conjunctions of the same time


def moving_alongside(parsed: Parse) -> str | None:
    """The speaker the only object of a verb asked of the robot, and the subject of a clause it
    opens ("buttress me as I totter to the chair", "X me while I climb") whose verb's most
    frequent sense is a motion (WordNet verb.motion): the robot is to be beside the user's
    own moving body, the support task, whatever the first verb. The step text, else None."""
    speaker, words = sense_params().speaker, parsed.words
    for verb in verbs(parsed):
        if in_subordinate_clause(parsed, verb.index):
            continue
        objects = [o for o in parsed.linked(verb.index, "O") if o > verb.index]
        if len(objects) != 1 or words[objects[0]].text.lower() not in speaker:
            return None
        first = wordnet.dominant_senses(verb.lemma, "v", sense_params().dominant_fraction)
        if first and first[0].lexname() in sense_params().speech_lexnames:
            return None  # "tell me as I go": words, not a body beside the user's
        for conj in (c for c in parsed.linked(verb.index, "MV") if words[c].text.lower() in _MEANWHILE):
            subjects = [s for s in parsed.linked(conj, "Cs") if words[s].text.lower() in speaker]
            for clause_verb in (c for c in parsed.linked(conj, "CV") if c > conj and subjects):
                lemma = wordnet.lemma(words[clause_verb].text, "v")
                senses = wordnet.dominant_senses(lemma, "v", sense_params().dominant_fraction)
                if senses and senses[0].lexname() == "verb.motion":
                    return (f"alongside: {verb.lemma!r} {words[objects[0]].text!r} while the speaker "
                            f"{lemma!r}s ({senses[0].name()}, verb.motion): the user's own body moves; support")
        return None
    return None
