"""WordNet from the Debian ``wordnet-base`` files, read with nltk's WordNet reader.

Two things stand between nltk 3.10 and ``/usr/share/wordnet``:

* nltk's path security opens corpus files only below an allowed root; the roots are
  the entries of ``nltk.data.path``. We add exactly two entries (the Debian folder and
  our cache folder) instead of switching the security off.
* Debian ships no ``lexnames`` file, which the reader opens first. We write it from
  ``tab/data/wordnet_lexnames.txt`` into a cache folder (``$KNOWPLAN_CACHE_DIR`` or
  ``$XDG_CACHE_HOME/knowplan`` or ``~/.cache/knowplan``, never ``/usr``) and open it
  there, through a second nltk reader rooted at that folder, so both files pass nltk's
  checks.

The reader also skips nltk's mapping to the OMW multilingual data (``map_wn``): it would
look for nltk's own downloaded WordNet, which is not there and not needed.
"""

from __future__ import annotations

import os
import threading
import warnings
from collections import deque
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from core.errors import LanguageDataError, LanguageToolMissing
from tab.lexicon import DATA_DIR

WORDNET_DIR = Path("/usr/share/wordnet")
DEBIAN_PACKAGE = "wordnet-base"
_REQUIRED = ("index.verb", "data.verb", "index.noun", "data.noun", "verb.exc", "noun.exc")
_lock = threading.Lock()
_CACHE_ENTRIES = 200_000  # WordNet has ~150,000 lemmas and ~210,000 sense keys


def cache_dir() -> Path:
    """Where generated files go (created on demand)."""
    root = os.environ.get("KNOWPLAN_CACHE_DIR") or os.environ.get("XDG_CACHE_HOME")
    base = Path(root) if root else Path.home() / ".cache"
    return (base if os.environ.get("KNOWPLAN_CACHE_DIR") else base / "knowplan") / "wordnet"


def _write_lexnames(folder: Path) -> None:
    wanted = (DATA_DIR / "wordnet_lexnames.txt").read_text(encoding="utf-8")
    target = folder / "lexnames"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if not target.exists() or target.read_text(encoding="utf-8") != wanted:
            tmp = folder / f".lexnames.{os.getpid()}"
            tmp.write_text(wanted, encoding="utf-8")
            tmp.replace(target)  # atomic: a parallel process never reads half a file
    except OSError as exc:
        raise LanguageDataError(f"cannot write WordNet's lexnames file into the cache folder {folder} ({exc}); "
                                f"set KNOWPLAN_CACHE_DIR to a writable folder") from exc


def check_wordnet_files(folder: Path = WORDNET_DIR) -> None:
    """``LanguageToolMissing`` naming the Debian package when ``folder`` lacks a WordNet file."""
    missing = [name for name in _REQUIRED if not (folder / name).is_file()]
    if missing:
        raise LanguageToolMissing(f"WordNet files {missing} are missing from {folder}; install the Debian "
                                  f"package {DEBIAN_PACKAGE!r} (apt-get install {DEBIAN_PACKAGE})")


def _remember(cache: dict, key, value) -> None:
    """Store ``value``; a full cache starts again (bounded: a server hearing new words for days)."""
    if len(cache) >= _CACHE_ENTRIES:
        cache.clear()
    cache[key] = value


@lru_cache(maxsize=1)
def reader():
    """The one WordNet reader of the process (loading the index takes ~3 s, once)."""
    check_wordnet_files(WORDNET_DIR)
    import nltk.data
    from nltk.corpus.reader.api import CorpusReader
    from nltk.corpus.reader.wordnet import WordNetCorpusReader

    folder = cache_dir()
    _write_lexnames(folder)
    with _lock:
        for root in (str(WORDNET_DIR), str(folder)):
            if root not in nltk.data.path:
                nltk.data.path.append(root)
    lexnames = CorpusReader(str(folder), ["lexnames"])

    class DebianWordNet(WordNetCorpusReader):
        def open(self, fileid):
            if fileid == "lexnames":
                return lexnames.open("lexnames")
            return super().open(fileid)

        def map_wn(self, version="wordnet"):
            return None

        def lemma_count(self, lemma):
            # nltk searches cntlist.rev on disk at every call (half of a command's classification
            # time, issue 31): each sense key's count is read once per process, then remembered
            key = (lemma._lang, lemma._key)
            value = counts.get(key)
            if value is None:
                with _lock:  # one file handle: one search at a time
                    value = super().lemma_count(lemma)
                    _remember(counts, key, value)
            return value

        def synsets(self, lemma, pos=None, lang="eng", check_exceptions=True):
            # the same words are looked up by many stages of one command: each lookup is built
            # once per process (a new list each call, so no caller can change another's)
            key = (lemma, pos, lang, check_exceptions)
            value = found.get(key)
            if value is None:
                with _lock:
                    value = tuple(super().synsets(lemma, pos, lang, check_exceptions))
                    _remember(found, key, value)
            return list(value)

    counts: dict[tuple[str, str], int] = {}
    found: dict[tuple, tuple] = {}

    with warnings.catch_warnings():  # "multilingual functions are not available": we use none
        warnings.simplefilter("ignore")
        return DebianWordNet(str(WORDNET_DIR), None)


@lru_cache(maxsize=4096)
def lemma(word: str, pos: str) -> str:
    """The WordNet base form of ``word`` (``pos`` "v" or "n"): brought -> bring, cans -> can."""
    base = reader().morphy(word.lower().replace(" ", "_"), pos)
    return base.replace("_", " ") if base else word.lower()


@lru_cache(maxsize=4096)
def is_verb(word: str) -> bool:
    return bool(reader().synsets(word.replace(" ", "_"), "v"))


@dataclass(frozen=True)
class VerbMapping:
    """A verb mapped to a known one: ``known`` reached at hypernym ``depth`` through ``synset``."""

    verb: str
    known: str
    depth: int  # 0: a synonym (same synset); n: through n hypernym steps
    synset: str


def _parents(synset, *, instances: bool = False) -> list:
    """``synset``'s hypernyms (and instance hypernyms) by name: nltk keeps them in a set, whose
    order follows the interpreter's hash seed, and the first one reached names the answer."""
    parents = synset.hypernyms() + (synset.instance_hypernyms() if instances else [])
    return sorted(parents, key=lambda parent: parent.name())


def _up_hypernyms(verb: str, queue: deque, seen: set[str], known: dict[str, str], *, max_depth: int,
                  max_synsets: int) -> VerbMapping | None:
    """Breadth-first up the hypernyms of the (synset, depth) pairs in ``queue``: the first synset
    in ``known`` gives the mapping; at most ``max_depth`` levels and ``max_synsets`` synsets."""
    visited = 0
    while queue and visited < max_synsets:
        synset, depth = queue.popleft()
        visited += 1
        if synset.name() in known:
            return VerbMapping(verb, known[synset.name()], depth, synset.name())
        if depth < max_depth:
            for parent in _parents(synset):
                if parent.name() not in seen:
                    seen.add(parent.name())
                    queue.append((parent, depth + 1))
    return None


@lru_cache(maxsize=4096)
def nearest_known_verb(verb: str, senses: tuple[tuple[str, str], ...], *, max_depth: int,
                       max_synsets: int) -> VerbMapping | None:
    """Breadth-first from ``verb``'s synsets (most frequent sense first) up their hypernyms,
    at most ``max_depth`` levels and ``max_synsets`` synsets: the first synset that is one of
    ``senses`` (synset name -> known verb) gives the mapping (synonyms before hypernyms).
    None when no sense is reached."""
    known = dict(senses)
    wn = reader()
    start = wn.synsets(verb.replace(" ", "_"), "v")
    queue = deque((synset, 0) for synset in start)
    seen = {synset.name() for synset in start}
    return _up_hypernyms(verb, queue, seen, known, max_depth=max_depth, max_synsets=max_synsets)


def _dominant(synsets: list, word: str, fraction: float) -> list:
    """The senses of ``word`` whose tagged-corpus frequency (SemCor counts of its lemma in the
    synset) is at least ``fraction`` of its most frequent sense's; all of them, in WordNet's
    order, when the corpus tagged none (no evidence to set any sense aside: "mug")."""
    key = word.replace(" ", "_").lower()
    counts = [sum(lem.count() for lem in s.lemmas() if lem.name().lower() == key) for s in synsets]
    top = max(counts, default=0)
    if top == 0:
        return list(synsets)
    return [s for s, c in zip(synsets, counts) if c >= fraction * top]


@lru_cache(maxsize=4096)
def nearest_sense(verb: str, senses: tuple[tuple[str, str], ...], *, max_depth: int, max_synsets: int,
                  dominant_fraction: float) -> VerbMapping | None:
    """Like ``nearest_known_verb``, with the rejection by sense distance: a synonym (``verb`` a
    lemma of one of ``senses``) counts in any of its senses, but hypernym steps start only from
    its dominant senses (``_dominant``), so a rare sense ("turn": "cause to rotate", 8 of 230
    tagged uses) cannot carry a verb to a table verb its usual meaning is far from."""
    known = dict(senses)
    wn = reader()
    start = wn.synsets(verb.replace(" ", "_"), "v")
    for synset in start:
        if synset.name() in known:
            return VerbMapping(verb, known[synset.name()], 0, synset.name())
    queue = deque((synset, 0) for synset in _dominant(start, verb, dominant_fraction))
    seen = {synset.name() for synset, _ in queue}
    return _up_hypernyms(verb, queue, seen, known, max_depth=max_depth, max_synsets=max_synsets)


@lru_cache(maxsize=4096)
def has_sense_within(verb: str, targets: frozenset[str], *, max_depth: int, dominant_fraction: float) -> str | None:
    """The first synset of ``targets`` that a dominant sense of ``verb`` is, or reaches within
    ``max_depth`` hypernym steps (desire.v.01 for "want", "like" through wish.v.02); else None."""
    wn = reader()
    start = wn.synsets(verb.replace(" ", "_"), "v")
    frontier = _dominant(start, verb, dominant_fraction)
    for _ in range(max_depth + 1):
        for synset in frontier:
            if synset.name() in targets:
                return synset.name()
        frontier = [parent for synset in frontier for parent in _parents(synset)]
    return None


@lru_cache(maxsize=4096)
def noun_anchors(noun: str, anchors: tuple[tuple[str, str], ...], *, dominant_fraction: float) -> tuple[str, str] | None:
    """(anchor synset, its label) for the first dominant sense of ``noun`` (most frequent first)
    whose hypernym closure holds one of ``anchors`` (synset -> label), the most specific anchor
    of that sense first; None when no dominant sense reaches one. "mug" -> drinking_vessel.n.01,
    "breakfast" -> nutriment.n.01, "sofa" -> seat.n.03."""
    wn = reader()
    table = dict(anchors)
    synsets = wn.synsets(noun.replace(" ", "_"), "n")
    for synset in _dominant(synsets, noun, dominant_fraction):
        # breadth-first up the hypernyms (instance hypernyms too): the nearest anchor wins
        frontier, seen = [synset], {synset.name()}
        while frontier:
            for candidate in frontier:
                if candidate.name() in table:
                    return candidate.name(), table[candidate.name()]
            nxt = []
            for candidate in frontier:
                for parent in _parents(candidate, instances=True):
                    if parent.name() not in seen:
                        seen.add(parent.name())
                        nxt.append(parent)
            frontier = nxt
    return None


def dominant_senses(word: str, pos: str, fraction: float) -> list:
    """The dominant synsets of ``word`` (see ``_dominant``)."""
    return _dominant(reader().synsets(word.replace(" ", "_"), pos), word, fraction)


@lru_cache(maxsize=4096)
def shares_sense(verb: str, senses: frozenset[str]) -> bool:
    """Some synset of ``verb`` is one of ``senses`` (synset names): "sit down" is sit_down.v.01."""
    return any(s.name() in senses for s in reader().synsets(verb.replace(" ", "_"), "v"))
