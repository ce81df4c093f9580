"""Typing slips in a command: a word the parser does not know, read as the English word one
edit away that WordNet knows best.

Norvig's corrector over WordNet's and the parser's vocabulary: the candidates are the words
one transposition, deletion, insertion or replacement away. Those that keep the consonants as
typed (doubled letters as one) come first: the slip is in the vowels, dropped or misheard as
texting and spelling by ear do ("watr" -> water, not wart; "hlp" -> help, "glas" -> glass).
Among them, then among the others, a letter swapped, doubled or left out before a wrong letter
("feeed" -> feed); then a closed-class word the parser knows ("teh" -> the), then the one
WordNet's tagged corpus (SemCor counts) uses most, a word spelled as its WordNet lemma before an
inflection of the same count ("drnk" -> drink, not drank), then the edit kind in the order
transposition, deletion, insertion ("brign" -> bring). Only words the Link Grammar parser did not know are looked at, and only in a command the
parser took for English (``max_unknown_word_fraction``), so "xqzv plorf blick" stays unclassified.
"""

from __future__ import annotations

import string
from functools import lru_cache

from tab import wordnet

MIN_LENGTH = 3  # shorter words have too many neighbours one edit away to guess from
_VOWELS = frozenset("aeiou")


def edits1(word: str) -> dict[str, int]:
    """The strings one edit from ``word``, each with the kind of its edit in the order the
    slips of typing are tried: 0 two letters swapped ("brign"), 1 a letter too many ("feeed"),
    2 a letter missing ("stnd"), 3 a letter wrong."""
    letters = string.ascii_lowercase
    splits = [(word[:i], word[i:]) for i in range(len(word) + 1)]
    out: dict[str, int] = {}
    kinds = ([a + b[1] + b[0] + b[2:] for a, b in splits if len(b) > 1],
             [a + b[1:] for a, b in splits if b],
             [a + c + b for a, b in splits for c in letters],
             [a + c + b[1:] for a, b in splits if b for c in letters])
    for kind, candidates in enumerate(kinds):
        for candidate in candidates:
            if candidate != word and len(candidate) >= MIN_LENGTH:
                out.setdefault(candidate, kind)
    return out


@lru_cache(maxsize=8192)
def rank(word: str) -> int | None:
    """How likely ``word`` is as the meant word, or None when it is no word: a WordNet lemma
    spelled so ranks by how often WordNet's tagged corpus (SemCor) uses it; a word only the
    parser knows ranks as its WordNet base form ("freed" as "free"), or above every other when
    it has none (a closed-class word: "the", "you", the most frequent words of English).
    WordNet's morphology alone proves nothing ("scruber" is no comparative of "scrub")."""
    from tab.parse import known_to_parser

    wn = wordnet.reader()
    exact = wn.lemmas(word)
    if exact:
        return sum(lemma.count() for lemma in exact)
    if not known_to_parser(word):
        return None
    bases = {base for pos in ("n", "v", "a", "r") if (base := wn.morphy(word, pos))}
    if not bases:
        return 10 ** 9
    return sum(lemma.count() for base in bases for lemma in wn.lemmas(base))


@lru_cache(maxsize=4096)
def correction(word: str) -> str | None:
    """The word one edit from ``word`` most likely meant (``rank``), or None (too short, not
    letters, or nothing one edit away is known). Called for the words the parser did not know."""
    word = word.lower()
    if len(word) < MIN_LENGTH or not word.isalpha() or wordnet.reader().lemmas(word):
        return None  # a WordNet word the parser lacks ("scrubber") is meant as written
    typed = consonants(word)
    lemmas = wordnet.reader().lemmas
    scored = [(consonants(c) != typed, kind == 3, -r, not lemmas(c), kind, c) for c, kind in edits1(word).items()
              if (r := rank(c))]
    return min(scored)[-1] if scored else None


def consonants(word: str) -> str:
    """The consonants of ``word`` in order, a doubled letter as one: "water", "watr" -> "wtr"."""
    out = []
    for char in word:
        if char not in _VOWELS and (not out or out[-1] != char):
            out.append(char)
    return "".join(out)
