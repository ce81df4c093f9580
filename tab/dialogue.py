"""The robot asks back (issue 31): "Which one: the coffee can, the soup can or the soda can?"

When a command grounds to several item classes and nothing else decides, the robot asks; the
answer (spoken, typed or a click) is read in the context of the question: a class name or a
word of it ("the soda can", "soda"), an ordinal ("the second", "the last one") or a colour
("the red one") where the item's colour is known. ``resolve`` gives the option meant or why
the answer fits none; the command layer asks again at most ``max_reasks`` times.

An object the store lacks ("bring me a banana") is answered with the classes of the nearest
kind (``nearest_kinds``): WordNet's Wu-Palmer similarity of the unknown noun to the words of
each class's label. Nothing about a particular world: the options, labels and colours come
from the caller (the KB and the scene).
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Sequence

from core.errors import CommandError, LanguageDataError, OptionError, shown
from tab import wordnet
from tab.classify import check_command
from tab.lexicon import DATA_DIR, load_data


@dataclass(frozen=True)
class DialogueParams:
    max_reasks: int
    ordinals: dict[str, int]
    colours: dict[str, tuple[float, float, float]]
    nearest_kinds: int


@lru_cache(maxsize=1)
def dialogue_params() -> DialogueParams:
    data = load_data("dialogue.yaml")
    try:
        return DialogueParams(int(data["max_reasks"]), {str(k).lower(): int(v) for k, v in data["ordinals"].items()},
                              {str(k): tuple(float(x) for x in v) for k, v in data["colours"].items()},
                              int(data["nearest_kinds"]))
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise LanguageDataError(f"{DATA_DIR / 'dialogue.yaml'}: missing or malformed field: {exc}") from exc


def colour_name(rgb: Sequence[float] | None) -> str | None:
    """The basic colour term nearest to ``rgb`` (0..1), or None when no colour is known."""
    if not rgb or len(rgb) < 3:
        return None
    colours = dialogue_params().colours
    return min(colours, key=lambda name: (math.dist(colours[name], rgb[:3]), name))


@dataclass(frozen=True)
class Option:
    """One answer the question offers: an item class, its words and colour (when known)."""

    cls: str
    words: str  # "coffee can"
    colour: str | None = None


def question(options: Sequence[Option]) -> str:
    """ "Which one: the coffee can, the soup can or the soda can?" """
    named = [f"the {o.words}" for o in options]
    listed = named[0] if len(named) == 1 else f"{', '.join(named[:-1])} or {named[-1]}"
    return f"Which one: {listed}?"


def word_tokens(text: str) -> list[str]:
    cleaned = "".join(c.lower() if c.isalnum() or c == "'" else " " for c in text)
    return [wordnet.lemma(t, "n") for t in cleaned.split()]


def resolve(answer: str, options: Sequence[Option]) -> tuple[int | None, str]:
    """(index of the option meant, how it was read) or (None, why the answer fits none).

    Bad text (``check_command``) fits none, naming the error; it is never raised from here."""
    try:
        text = check_command(answer)
    except CommandError as error:
        return None, f"{type(error).__name__}: {error}"
    tokens = word_tokens(text)
    params = dialogue_params()
    # a class name, or words of it: the option with the most of its words said ("the soda can":
    # 2 words of the soda can, 1 of the soup can; "soda"); a tie tells none apart ("the can")
    said = set(tokens)
    overlap = [len(set(word_tokens(o.words)) & said) for o in options]
    top = max(overlap, default=0)
    named = [i for i, n in enumerate(overlap) if n == top] if top else []
    if len(named) == 1:
        return named[0], f"{text!r} names the {options[named[0]].words}"
    ordinal = [params.ordinals[t] for t in tokens if t in params.ordinals]
    if len(ordinal) == 1 and not named:
        position = ordinal[0]
        index = len(options) - 1 if position == -1 else position - 1
        if 0 <= index < len(options):
            return index, f"{text!r} is the option in position {index + 1}"
        return None, f"{text!r}: there is no option {position} of {len(options)}"
    colours = [t for t in tokens if t in params.colours]
    if colours and not named:
        matching = [i for i, o in enumerate(options) if o.colour in colours]
        if len(matching) == 1:
            return matching[0], f"{text!r}: the {options[matching[0]].words} is the {options[matching[0]].colour} one"
        known = [o.colour for o in options if o.colour]
        return None, (f"{text!r}: {len(matching)} options are {colours[0]} (their colours: "
                      f"{', '.join(known) or 'unknown'})")
    if len(named) > 1:
        return None, f"{text!r} fits {len(named)} options: {', '.join(options[i].words for i in named)}"
    return None, f"{text!r} names none of the options"


def nearest_kinds(noun: str, labels: dict[str, str], count: int | None = None) -> list[str]:
    """The classes (class -> label words) whose label has the word nearest in WordNet to
    ``noun`` (Wu-Palmer similarity of the most frequent noun senses), best first."""
    count = count or dialogue_params().nearest_kinds
    wn = wordnet.reader()
    targets = wn.synsets(noun.split()[-1].replace(" ", "_"), "n")[:2]
    if not targets:
        return []
    scored = []
    for cls, words in labels.items():
        best = 0.0
        for word in words.split():
            for synset in wn.synsets(word, "n")[:2]:
                for target in targets:
                    best = max(best, target.wup_similarity(synset) or 0.0)
        scored.append((-best, cls))
    return [cls for _, cls in sorted(scored)[:count]]


class ScriptedUser:
    """A user who answers the robot's questions in words (seeded): wants ``wants`` (a class,
    or an instance) and names it by ``style``: "name" ("the soda can"), "ordinal" ("the
    third"), "colour" ("the red one", where the option's colour is known and unique, else its
    name) or "mixed" (one of these drawn per answer). An option it does not want it never picks:
    when none of the options is what it wants it says so (an answer that fits none).

    ``classes_of(cls)`` gives a class and its superclasses (the ontology), so a user who
    wants "Can" accepts the first can offered."""

    STYLES = ("name", "ordinal", "colour", "mixed")

    def __init__(self, wants: str, *, seed: int = 0, style: str = "name",
                 classes_of: Callable[[str], Sequence[str]] | None = None):
        if not isinstance(wants, str) or not wants.strip():
            raise OptionError(f"scripted user: wants: expected an item class or instance name, got {shown(wants)}")
        if style not in self.STYLES:
            raise OptionError(f"scripted user: style: expected one of {', '.join(self.STYLES)}, got {shown(style)}")
        self.wants, self.style = wants.strip(), style
        self.classes_of = classes_of or (lambda cls: (cls,))
        self._random = random.Random(seed)
        self.questions: list[str] = []

    def answer(self, asked: str, options: Sequence[Option]) -> str:
        self.questions.append(asked)
        wanted = [i for i, o in enumerate(options) if self.wants in set(self.classes_of(o.cls)) or o.cls == self.wants]
        if not wanted:
            return "none of those"
        index = wanted[0]
        style = self._random.choice(self.STYLES[:3]) if self.style == "mixed" else self.style
        option = options[index]
        if style == "ordinal":
            return f"the {_ORDINAL_WORDS[index]}" if index < len(_ORDINAL_WORDS) else f"the {option.words}"
        if style == "colour" and option.colour and [o.colour for o in options].count(option.colour) == 1:
            return f"the {option.colour} one"
        return f"the {option.words}, please"


_ORDINAL_WORDS = ("first", "second", "third", "fourth", "fifth", "sixth")


class GivenAnswers:
    """Answers given in advance, one per question in order (typed on the command line, posted
    from the page); when they run out, the next answer is empty (which fits no option)."""

    def __init__(self, answers: Sequence[str]):
        self.answers = list(answers)
        self.questions: list[str] = []

    def answer(self, asked: str, options: Sequence[Option]) -> str:
        self.questions.append(asked)
        return self.answers.pop(0) if self.answers else ""
