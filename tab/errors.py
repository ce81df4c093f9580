"""Errors of the spoken-command layer, under knowplan's one root ``kb.errors.KnowplanError``.

A malformed command (not text, empty, longer than the cap, characters a spoken sentence
does not hold) raises ``CommandError``; a well-formed sentence the classifier cannot use
(no verb, an unknown verb, not English) is not an error but an ``unclassified`` result
with its reason. A missing parser or WordNet is ``LanguageToolMissing``, naming the
Debian package to install.
"""

from __future__ import annotations

from kb.errors import KnowplanError


class CommandError(KnowplanError, ValueError):
    """A command text is malformed (names the value and what was expected)."""


class LanguageToolMissing(KnowplanError, RuntimeError):
    """The Link Grammar parser or the WordNet files are not installed (names the Debian package)."""


class LanguageDataError(KnowplanError, ValueError):
    """A data file of ``tab/data/`` is malformed (names the file, field and expectation)."""


class GroundingError(KnowplanError, ValueError):
    """A grounding cannot give a goal: ambiguous, an unknown noun, or a category without an object."""
