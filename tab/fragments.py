"""The fragment stage of the classifier (``tab/classify.py``, after ``tab/frames.py``): a
command without a verb, or a verbless phrase before the first comma ("My glasses, I can't read
the label"), read as the request with its verb left out. A path first ("out of bed") is the
user moving (support); an object sent to a place ("the boxes into the garage") is move, to the
speaker's mouth feed; an object alone is asked for as in the desire stage (pass, or feed when
its column allows feed, or a portion taken by mouth). A greeting ("hello robot", "good night")
names no physical thing and stays unclassified. Labelling convention: docs/commands.md.
"""

from __future__ import annotations

from tab import wordnet
from tab.frames import frame_params, physical, portion, traversed
from tab.lexicon import VerbTable
from tab.parse import Parse, nouns
from tab.stages import Staged, column_categories, sense_params

_SEGMENT_ENDS = (",", "!", "?", ";", ".")


def fragment(parsed: Parse, table: VerbTable, not_clues: frozenset[str]) -> Staged | None:
    """The fragment stage (module docstring) on the words before the first comma, "!" or "?"
    (all of them when there is none), when none of those is a verb but "please"; else None."""
    words = list(parsed.words)
    end = next((i for i, w in enumerate(words) if w.text in _SEGMENT_ENDS and i > 0), len(words))
    places = sense_params().path_words | sense_params().destination_words
    if end + 1 < len(words) and words[end].text == "," and words[end + 1].text.lower() in places:
        # "These dirty cups, to the sink please": the place after the comma belongs to the phrase
        end = next((i for i, w in enumerate(words) if w.text in _SEGMENT_ENDS and i > end + 1), len(words))
    segment = [w for w in words[:end] if w.pos != "punctuation" and w.lemma not in ("please",)]
    params = sense_params()
    place_words = params.path_words | params.destination_words
    # a noun before its content ("my cup -Dmu- of tea") is the thing asked for, not a determiner
    determiners = {left for left, label, right in parsed.links if label.startswith("D") and left < right
                   and (words[left].pos != "noun" or words[left].lemma in not_clues)}
    # a verb-tagged last word linking nothing after it, that WordNet has as a noun, ends a noun
    # phrase the parser misread ("the coffee can": a modal with nothing to govern)
    nounish = frozenset(w.index for w in words[:end] if w.pos == "verb" and w.index + 1 >= end
                        and not any(left == w.index and right > w.index for left, _, right in parsed.links)
                        and wordnet.reader().synsets(wordnet.lemma(w.text, "n"), "n"))
    # an adjective-tagged last word after a determiner names the thing ("the remote, please")
    # when its dominant noun sense is a physical thing
    nounish |= {w.index for w in words[:end] if w.pos == "adjective" and w.index + 1 >= end
                and any(d < w.index for d in parsed.linked(w.index, "D")) and wordnet.reader().synsets(w.text.lower(), "n")
                and physical(w.text.lower(), dominant=True)}  # "the good, please": no thing
    segment = [w for w in segment if w.index not in determiners]
    if len(segment) == 1 and segment[0].pos in ("other", "adjective") and wordnet.reader().synsets(
            wordnet.lemma(segment[0].text, "n"), "n") and physical(wordnet.lemma(segment[0].text, "n"), dominant=True):
        # one word asked for alone ("Remote, please."): an adjective cannot be, so a word WordNet has as
        # both names the thing when its dominant noun sense is physical ("Quiet, please": no thing)
        nounish |= {segment[0].index}
    if any(w.text.lower() in ("not", "never", "no") or w.text.lower().endswith("n't") for w in segment):
        return None  # "never mind", "not now": a refusal asks for nothing
    if len(segment) == 1 and _used_as_verb(segment[0]):
        return None  # "Stop.": an imperative alone, which WordNet's corpus uses as a verb far more
    if not segment or any(w.pos == "verb" and w.text.lower() not in place_words and not _noun_like(w, not_clues)
                          and not _modifier(parsed, w, not_clues) and w.index not in nounish
                          for w in segment) or _names_no_thing(segment):
        return None
    first_path = next((i for i, w in enumerate(segment) if w.text.lower() in place_words), None)
    things = [(i, wordnet.lemma(w.text, "n")) for i, w in enumerate(segment) if _noun_like(w, not_clues, nounish)
              and w.text.lower() not in place_words]
    before = [(i, lemma) for i, lemma in things if first_path is None or i < first_path]
    said = " ".join(w.text for w in segment)
    if first_path is not None and not before:
        return Staged("support", None, None, (f"fragment: {said!r} names a path first and no object: the user is "
                                              f"to go there; support",))
    if not before or not all(portion(lemma) or physical(lemma) for _, lemma in before):
        return None  # "hello robot", "thank you": a greeting or a thanks names no object asked for
    run = [before[0]]  # the head of the first noun phrase: the last of its nouns ("the coffee can")
    for index, lemma in before[1:]:
        if index == run[-1][0] + 1:
            run.append((index, lemma))
    thing = run[-1][1]
    if wordnet.noun_anchors(thing.split()[-1], frame_params().operated, dominant_fraction=params.dominant_fraction) \
            and (first_path is None or not _sent(segment[first_path:], params)):
        return Staged("unclassified", None, None, (  # "The lights in the hall."
            f"fragment: {said!r} names {thing!r}, a thing operated where it is (operated_in_place in "
            f"senses.yaml), not one to hand over or move; none of the four tasks",))
    if first_path is not None and (why := _fetched(parsed, segment[first_path:])):
        asked = _asked_for(said, thing, table)
        return asked and Staged(asked.category, None, None, (f"{asked.steps[0]}; {why}", *asked.steps[1:]))
    if first_path is not None:
        if traversed(thing, table):
            return Staged("support", None, None, (f"fragment: {said!r}: {thing!r} is a place the body moves along; "
                                                  f"support",))
        after = [lemma for i, lemma in things if i > first_path]
        if after and wordnet.noun_anchors(after[0], frame_params().mouth, dominant_fraction=params.dominant_fraction):
            return Staged("feed", None, None, (f"fragment: {said!r} sends {thing!r} to the speaker's "
                                               f"{after[0]!r}; feed",))
        return Staged("move", None, None, (f"fragment: {said!r} sends {thing!r} to a place; move",))
    return _asked_for(said, thing, table)


def _asked_for(said: str, thing: str, table: VerbTable) -> Staged | None:
    """An object alone: asked for as in the desire stage; a portion is fed; no physical thing: None."""
    if (found := portion(thing)) is not None:
        return Staged("feed", None, None, (f"fragment: {said!r} asks for {thing!r}, a portion taken by mouth "
                                           f"(WordNet {found}); feed",))
    if not physical(thing):
        return None
    allowed, why = column_categories(thing, table)
    if traversed(thing, table):
        return Staged("support", None, None, (f"fragment: {said!r}: {thing!r} is a place the body moves along; "
                                              f"support",))
    goes = wordnet.noun_anchors(thing.split()[-1], frame_params().body_destinations,
                                dominant_fraction=sense_params().dominant_fraction)
    if goes is not None and "pass" not in allowed:
        return Staged("support", None, None, (f"fragment: {said!r}: {thing!r} is a place the body goes to or rests "
                                              f"on (WordNet {goes[0]}), not a thing handed over; support",))
    category = "feed" if "feed" in allowed else "pass"
    told = f"{why}: it allows {', '.join(allowed)}" if allowed else "it names no column of Table 3.1"
    return Staged(category, None, None, (f"fragment: {said!r} asks to be given {thing!r} (a request without "
                                         f"its verb)", f"object: {told}; {category}"))


def _sent(after, params) -> bool:
    """A path word of the fragment sends its thing somewhere ("the lamp into the bedroom"), not
    only says where it is ("the lights in the hall")."""
    return any(w.text.lower() in params.path_words | (params.destination_words - {"in", "on", "at"}) for w in after)


def _fetched(parsed: Parse, after) -> str | None:
    """Why the path of a fragment's object is its fetching, not its moving elsewhere: its goal is
    the speaker's place ("the remote over here", "to me": ``roles.goal_is_speaker``), or every
    path word names a source ("off the hook", "from the kitchen", "out of the drawer"); else None."""
    from tab.roles import goal_is_speaker

    params = sense_params()
    if (goal := goal_is_speaker(parsed, after[0].index - 1)) is not None:
        return f"{goal!r}: the speaker's place is its goal"
    places = [w for w in after if w.text.lower() in params.path_words | params.destination_words]
    following = {w.index: parsed.words[w.index + 1].text.lower() if w.index + 1 < len(parsed.words) else ""
                 for w in places}
    if places and all(w.text.lower() in params.source_words or following[w.index] == "of" for w in places):
        return f"{' '.join(w.text for w in places)!r} names where it is fetched from"
    return None


def _noun_like(word, not_clues: frozenset[str], nounish: frozenset[int] = frozenset()) -> bool:
    """A noun of the fragment: tagged so, or a word the parser left unlinked that WordNet has as
    a noun (and not as a closed-class word: determiners, pronouns have no WordNet entry)."""
    if word.lemma in not_clues or word.text.lower() in sense_params().speaker:
        return False
    if word.pos == "noun" or word.index in nounish:
        return True
    if word.pos not in ("other", "verb"):
        return False
    wn = wordnet.reader()
    noun, verb = wordnet.lemma(word.text, "n"), wordnet.lemma(word.text, "v")
    as_noun = [lem.count() for s in wn.synsets(noun, "n") for lem in s.lemmas() if lem.name().lower() == noun]
    as_verb = [lem.count() for s in wn.synsets(verb, "v") for lem in s.lemmas() if lem.name().lower() == verb]
    if not as_noun or wn.synsets(word.text.lower(), "a"):
        return False
    # the parser may tag a fragment's first word a verb ("Plates in the dishwasher!"): the word
    # is read as the part of speech WordNet's tagged corpus uses it as more often
    return word.pos == "other" or sum(as_noun) >= sum(as_verb)


def _used_as_verb(word) -> bool:
    """WordNet's tagged corpus uses the word as a verb at least ``_VERB_TO_NOUN`` times as often
    as a noun ("stop": 162 to 11; not "drink", "sip", "water"): a one-word command so is a verb."""
    wn = wordnet.reader()
    noun, verb = wordnet.lemma(word.text, "n"), wordnet.lemma(word.text, "v")
    as_noun = sum(lem.count() for s in wn.synsets(noun, "n") for lem in s.lemmas() if lem.name().lower() == noun)
    as_verb = sum(lem.count() for s in wn.synsets(verb, "v") for lem in s.lemmas() if lem.name().lower() == verb)
    return as_verb >= _VERB_TO_NOUN * max(as_noun, 1)


_VERB_TO_NOUN = 10  # an order of magnitude: "sip" (7 to 2) or "bite" (15 to 2) stay nouns asked for


def _names_no_thing(segment) -> bool:
    """Two words of the fragment make a WordNet noun that is no physical thing ("good night",
    "thank you" is no noun but "hello" alone is one): a greeting or a farewell, not a request."""
    texts = [w.text.lower() for w in segment]
    for first, second in zip(texts, texts[1:]):
        if wordnet.reader().synsets(f"{first}_{second}", "n") and not physical(f"{first}_{second}"):
            return True
    return False


def _modifier(parsed: Parse, word, not_clues: frozenset[str]) -> bool:
    """A word the parser tagged a verb that is an adjective before a noun ("these dirty.v cups")."""
    nxt = word.index + 1
    persons = set(sense_params().speaker) | {"you"}
    if any(parsed.words[s].text.lower() in persons for s in parsed.linked(word.index, "S") if s < word.index):
        return False  # "I like cats": a verb with a person as its subject is a verb
    return bool(wordnet.reader().synsets(word.text.lower(), "a")) and nxt < len(parsed.words) \
        and _noun_like(parsed.words[nxt], not_clues)


_MOVERS = frozenset({"noun.person", "noun.animal"})  # the living move themselves


def thing_to_place(parsed: Parse) -> Staged | None:
    """Stage "place": a thing, not a person or an animal, is the subject of a verb of motion or
    position (WordNet verb.motion, verb.stative) that sends it to a physical place ("the heavy
    box belongs in the garage", "the basket needs to go upstairs"): said to the robot, the thing
    is to be moved there; move. Light verbs ("the keys are on the table") say where it is, the
    past ("it slipped under the bed") what happened; a verb addressed to the robot decides.""" 
    from tab.lexicon import classifier_params
    from tab.parse import verbs

    from tab.frames import addressed

    light = frozenset(classifier_params().light_verbs)
    empty = light | frozenset(classifier_params().carrier_verbs)  # "can you help?" asks nothing of its own
    heads = dict(nouns(parsed))
    found = verbs(parsed)
    if any(addressed(parsed, v.index) and v.lemma not in empty for v in found):
        return None  # "my glasses slipped under the bed, could you get them": the request decides
    for verb in found:
        text = parsed.words[verb.index].text.lower()
        if verb.lemma in light or text not in (verb.lemma, f"{verb.lemma}s", f"{verb.lemma}es"):
            continue  # only the present says where a thing goes ("belongs", "go"; not "slipped")
        if any(o > verb.index for o in parsed.linked(verb.index, "O")):
            continue  # a verb with an object moves that, not its subject ("take me out to the patio")
        subject = _subject_of(parsed, verb.index)
        if subject is None or subject not in heads or not physical(heads[subject]):
            continue
        senses = wordnet.dominant_senses(heads[subject].split()[-1], "n", sense_params().dominant_fraction)
        lexnames = {s.lexname() for s in wordnet.dominant_senses(verb.lemma, "v", sense_params().dominant_fraction)}
        if not senses or senses[0].lexname() in _MOVERS or not lexnames & {"verb.motion", "verb.stative"}:
            continue
        place = _place_after(parsed, verb.index)
        if place is not None:
            return Staged("move", None, None, (f"place: {heads[subject]!r}, a thing, is the subject of {verb.lemma!r} "
                                               f"to {place!r}: it is to be moved there; move",))
    return None


def _subject_of(parsed: Parse, index: int) -> int | None:
    """The verb's subject (an ``S`` link from the left), or that of the verb whose "to" governs it
    ("the basket -S- needs -TO- to go")."""
    from tab.frames import comma_between

    subjects = [s for s in parsed.linked(index, "S") if s < index and not comma_between(parsed, s, index)]
    if subjects:
        return subjects[0]
    if index > 0 and parsed.words[index - 1].text.lower() == "to":
        for left, label, right in parsed.links:
            if right == index - 1 and label.startswith("TO") and left < right:
                return _subject_of(parsed, left)
    return None


def _place_after(parsed: Parse, index: int) -> str | None:
    """The place the verb's clause sends its subject to: a path adverb ("upstairs") or a
    destination word whose object is a physical thing, not a person or an animal ("in the
    garage"), before the next verb."""
    params = sense_params()
    for position in range(index + 1, len(parsed.words)):
        word = parsed.words[position]
        if word.pos == "verb" or word.text in (",", ";"):
            return None
        text = word.text.lower()
        if text in params.path_words and not parsed.linked(position, "J") and text not in params.destination_words:
            return text  # "upstairs", "downstairs"
        if text in params.destination_words | params.path_words:
            for place in parsed.linked(position, "J"):
                lemma = wordnet.lemma(parsed.words[place].text, "n")
                senses = wordnet.dominant_senses(lemma, "n", sense_params().dominant_fraction)
                if place > position and physical(lemma) and not (senses and senses[0].lexname() in _MOVERS):
                    return lemma  # not a person ("the towel belongs to my husband": whose it is)
    return None
