"""The data files of ``tab/data/``, read once: Table 3.1, the classifier's tunables, noun synonyms."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from core.errors import LanguageDataError

DATA_DIR = Path(__file__).resolve().parent / "data"


def load_data(name: str) -> dict[str, Any]:
    """A YAML mapping of the language data folder (`tab/data`); `LanguageDataError` if unreadable."""
    path = DATA_DIR / name
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise LanguageDataError(f"{path}: cannot read: {exc}") from exc
    if not isinstance(data, dict):
        raise LanguageDataError(f"{path}: expected a mapping at the top level, got {type(data).__name__}")
    return data


@dataclass(frozen=True)
class VerbTable:
    """Table 3.1: verb -> feature vector over ``nouns``; category -> keyword verb."""

    nouns: tuple[str, ...]
    vectors: dict[str, tuple[int, ...]]
    categories: dict[str, str]
    printed: frozenset[str]  # the verbs of the printed table (the others come from the text)
    senses: dict[str, str] = field(default_factory=dict)  # WordNet synset name -> the table verb it is a sense of


@lru_cache(maxsize=1)
def verb_table() -> VerbTable:
    data = load_data("verbs.yaml")
    nouns = tuple(data.get("nouns") or ())
    printed = data.get("table_3_1") or {}
    extra = data.get("listed_in_text") or {}
    vectors: dict[str, tuple[int, ...]] = {}
    for section, rows in (("table_3_1", printed), ("listed_in_text", extra)):
        for verb, row in rows.items():
            if not isinstance(row, list) or len(row) != len(nouns) or any(v not in (0, 1) for v in row):
                raise LanguageDataError(f"{DATA_DIR / 'verbs.yaml'}: {section}.{verb}: expected {len(nouns)} "
                                        f"values of 0 or 1 (one per noun), got {row!r}")
            vectors[str(verb)] = tuple(row)
    categories = {str(c): str(k) for c, k in (data.get("categories") or {}).items()}
    for category, keyword in categories.items():
        if keyword not in vectors:
            raise LanguageDataError(f"{DATA_DIR / 'verbs.yaml'}: categories.{category}: keyword {keyword!r} "
                                    f"has no row; known verbs: {', '.join(vectors)}")
    senses: dict[str, str] = {}
    for verb, synsets in (data.get("wordnet_senses") or {}).items():
        if verb not in vectors:
            raise LanguageDataError(f"{DATA_DIR / 'verbs.yaml'}: wordnet_senses.{verb}: not a verb of the table; "
                                    f"known: {', '.join(vectors)}")
        for synset in synsets:
            senses[str(synset)] = str(verb)
    return VerbTable(nouns, vectors, categories, frozenset(printed), senses)


@dataclass(frozen=True)
class ClassifierParams:
    """The tunables of ``tab/data/classifier.yaml`` (documented there)."""

    max_command_chars: int
    max_command_words: int
    max_unlinked_words: int
    ambiguity_margin: float
    wordnet_max_depth: int
    wordnet_max_synsets: int
    allowed_punctuation: str
    max_unknown_word_fraction: float
    carrier_verbs: frozenset[str]
    light_verbs: frozenset[str]
    particles: frozenset[str]
    not_clues: frozenset[str]
    object_categories: frozenset[str]
    item_root: str
    furniture_root: str
    informal_spellings: dict[str, str] = field(default_factory=dict)


@lru_cache(maxsize=1)
def classifier_params() -> ClassifierParams:
    data = load_data("classifier.yaml")
    try:
        return ClassifierParams(
            max_command_chars=int(data["max_command_chars"]),
            max_command_words=int(data["max_command_words"]),
            max_unlinked_words=int(data["max_unlinked_words"]),
            ambiguity_margin=float(data["ambiguity_margin"]),
            wordnet_max_depth=int(data["wordnet_max_depth"]),
            wordnet_max_synsets=int(data["wordnet_max_synsets"]),
            allowed_punctuation=str(data["allowed_punctuation"]),
            max_unknown_word_fraction=float(data["max_unknown_word_fraction"]),
            carrier_verbs=frozenset(data["carrier_verbs"]),
            light_verbs=frozenset(data["light_verbs"]),
            particles=frozenset(data["particles"]),
            not_clues=frozenset(data["not_clues"]),
            object_categories=frozenset(data["object_categories"]),
            item_root=str(data["item_root"]),
            furniture_root=str(data["furniture_root"]),
            informal_spellings={str(k).lower(): str(v) for k, v in (data.get("informal_spellings") or {}).items()},
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise LanguageDataError(f"{DATA_DIR / 'classifier.yaml'}: missing or malformed field: {exc}") from exc


@lru_cache(maxsize=1)
def noun_synonyms() -> dict[str, tuple[str, ...]]:
    data = load_data("nouns.yaml")
    return {str(word).lower(): tuple(str(s).lower() for s in alternatives)
            for word, alternatives in (data.get("synonyms") or {}).items()}


# -- Table 3.1's arithmetic (eq. 3.2) -------------------------------------------------------
def cosine(a: tuple[int, ...], b: tuple[int, ...]) -> float:
    """Eq. 3.2: A.B / (|A| |B|); 0 when either vector is all zeros."""
    dot = sum(x * y for x, y in zip(a, b))
    norm = math.sqrt(sum(x * x for x in a)) * math.sqrt(sum(y * y for y in b))
    return dot / norm if norm else 0.0


def similarities(verb: str, table: VerbTable | None = None) -> dict[str, float]:
    """Cosine similarity of ``verb``'s vector to each category keyword's vector."""
    table = table or verb_table()
    vector = table.vectors[verb]
    return {category: round(cosine(vector, table.vectors[keyword]), 6)
            for category, keyword in table.categories.items()}


def close_categories(scores: dict[str, float], margin: float) -> tuple[str, ...]:
    """The categories within ``margin`` of the best similarity, best first, when there are
    at least two (an ambiguous verb); else ()."""
    best = max(scores.values(), default=0.0)
    close = tuple(sorted((c for c in scores if best - scores[c] <= margin), key=lambda c: -scores[c]))
    return close if len(close) > 1 else ()
