"""Checks of the text a user gives the TAB: task names, clues, test-action names.

Every text goes to SQL only as a bound parameter; these checks keep the stored text sane
(non-empty, printable, at most ``TEXT_CHARS``) and give a named error that quotes the value.
"""

from __future__ import annotations

from collections.abc import Iterable

from kb.errors import shown
from tab.bank_schema import TEXT_CHARS
from tab.errors_db import TabInputError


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


def clue_words(phrase: object, field: str = "clue") -> tuple[str, ...]:
    """A clue phrase as its sorted distinct lowercase words ("Hot  drink" -> ("drink", "hot"))."""
    text = check_text(phrase, field)
    return tuple(sorted({word.casefold() for word in text.split()}))


def check_clues(clues: Iterable[object], field: str = "clues") -> tuple[tuple[str, ...], ...]:
    """Each clue phrase as its words (``clue_words``); the same phrase twice counts once."""
    if isinstance(clues, str):
        raise TabInputError(f"{field}: expected a list of clues, got the text {shown(clues)}")
    phrases = []
    for position, clue in enumerate(clues):
        words = clue_words(clue, f"{field}[{position}]")
        if words not in phrases:
            phrases.append(words)
    return tuple(phrases)


def command_clues(clues: Iterable[object]) -> frozenset[str]:
    """A command's clues (the classifier's lemmas) as a set of lowercase words."""
    return frozenset(word for words in check_clues(clues, "clues") for word in words)
