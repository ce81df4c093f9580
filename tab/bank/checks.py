"""Checks of the text a user gives the TAB: task names, clues, test-action names.

Every text goes to SQL only as a bound parameter; these checks keep the stored text sane
(non-empty, printable, at most ``TEXT_CHARS``) and give a named error that quotes the value.
"""

from __future__ import annotations

from collections.abc import Iterable

from core.errors import shown
from tab.bank.schema import TEXT_CHARS
from core.errors import TabInputError


def check_text(value: object, field: str) -> str:
    """``value`` as a stored text: a str, not blank, printable, at most ``TEXT_CHARS`` characters."""
    if not isinstance(value, str):
        raise TabInputError(f"{field}: expected a text, got {type(value).__name__} {shown(value)}")
    if not value.strip():
        raise TabInputError(f"{field}: expected a non-empty text, got {shown(value)}")
    if len(value) > TEXT_CHARS:
        raise TabInputError(f"{field}: expected at most {TEXT_CHARS} characters, got {len(value)}: {shown(value)}")
    if not value.isprintable():
        raise TabInputError(f"{field}: expected printable characters (no control characters or newlines), "
                            f"got {shown(value)}")
    return value


def name_key(name: str) -> str:
    """The key a task name is looked up by: case and surrounding blanks do not matter."""
    return name.strip().casefold()


def clue_phrase(phrase: object, field: str = "clue") -> str:
    """A clue as stored: lowercase words separated by one blank ("Hot  Drink" -> "hot drink")."""
    return " ".join(check_text(phrase, field).casefold().split())


def phrase_words(phrase: str) -> tuple[str, ...]:
    """The distinct words of a stored clue phrase, sorted: all must be among a command's clues."""
    return tuple(sorted(set(phrase.split())))


def check_clues(clues: Iterable[object], field: str = "clues") -> tuple[str, ...]:
    """Each clue as a stored phrase (``clue_phrase``); the same phrase twice counts once."""
    if isinstance(clues, str):
        raise TabInputError(f"{field}: expected a list of clues, got the text {shown(clues)}")
    phrases: list[str] = []
    for position, clue in enumerate(clues):
        phrase = clue_phrase(clue, f"{field}[{position}]")
        if phrase not in phrases:
            phrases.append(phrase)
    return tuple(phrases)


def command_clues(clues: Iterable[object]) -> frozenset[str]:
    """A command's clues (the classifier's lemmas) as a set of lowercase words."""
    return frozenset(word for phrase in check_clues(clues, "clues") for word in phrase.split())
