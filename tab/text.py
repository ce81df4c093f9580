"""A command's text before the parser: the checks that refuse what is no spoken sentence
(``CommandError``), and the spellings of speech and typing the parser's dictionary lacks.
Nothing of the text reaches Prolog, SQL or a shell from here."""

from __future__ import annotations

import re
import unicodedata

from core.errors import CommandError, shown
from tab.lexicon import ClassifierParams, classifier_params
from tab.parse import known_to_parser


def check_command(text: object, params: ClassifierParams | None = None) -> str:
    """The command, stripped, or a ``CommandError`` naming what is wrong with it."""
    params = params or classifier_params()
    if not isinstance(text, str):
        raise CommandError(f"command: expected text, got {type(text).__name__} {shown(text)}")
    # NFKC: full-width and compatibility letters ("ｇｉｖｅ") read as the plain ones
    stripped = " ".join(unicodedata.normalize("NFKC", text).split())
    if not stripped:
        raise CommandError(f"command: expected a sentence, got an empty text {shown(text)}")
    if len(stripped) > params.max_command_chars:
        raise CommandError(f"command: {len(stripped)} characters, more than the cap of {params.max_command_chars} "
                           f"(max_command_chars in tab/data/classifier.yaml): {shown(stripped)}")
    if len(stripped.split()) > params.max_command_words:
        raise CommandError(f"command: {len(stripped.split())} words, more than the cap of {params.max_command_words} "
                           f"(max_command_words in tab/data/classifier.yaml): {shown(stripped)}")
    for position, char in enumerate(stripped):
        if not (char.isalnum() or char == " " or char in params.allowed_punctuation):
            raise CommandError(f"command: character {char!r} ({unicodedata.name(char, 'unnamed')}) at {position} is "
                               f"not expected in a spoken sentence (letters, digits, spaces and "
                               f"{params.allowed_punctuation!r} only): {shown(stripped)}")
    return stripped


def spelled_out(text: str, params: ClassifierParams) -> str:
    """ "I wanna get up" -> "I want to get up" (``informal_spellings`` in tab/data/classifier.yaml);
    a spaced dash as the comma it stands for;
    the pronoun "i" typed in lower case as "I" (the parser's dictionary knows only the capital);
    a capitalised first word the dictionary knows in lower case, in lower case."""
    text = re.sub(r"\bi\b", "I", text)
    # a dash between spaces joins two clauses as a comma does ("My breakfast - I can't manage the spoon")
    text = re.sub(r"\s+-+\s+", ", ", text)
    first = text.split(" ", 1)[0].rstrip(".,?!")
    if first[:1].isupper() and first[1:].islower() and known_to_parser(first.lower()):
        # a sentence's capital ("Tissues!": the parser does not downcase a one-word sentence)
        text = first.lower() + text[len(first):]
    for informal, words in params.informal_spellings.items():
        text = re.sub(rf"\b{re.escape(informal)}\b", words, text, flags=re.IGNORECASE)
    return text
