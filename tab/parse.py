"""Link Grammar parsing of a command: words with parts of speech, lemmas and links.

The parser is the thesis's own (section 3.3.1): Debian's ``link-grammar`` with its Python
binding ``python3-link-grammar``, installed for the system Python in
``/usr/lib/python3/dist-packages/linkgrammar``. Only that one package is imported from
there (by file location), not the whole ``dist-packages`` folder, whose other packages
would shadow the venv's. Its Info/Debug chatter ("No locale definition") goes to a handler
that keeps only errors.

Parts of speech come from the subscripts of the linkage's words (``pass.v``, ``cup.n``,
``red.a``, ``please.e``, ``picking.g``); lemmas from WordNet's morphology (brought ->
bring). Two structures are read from the links: a verb-particle link (``K``: "take up",
"put down") or a particle right after the verb ("picking up") makes a phrasal verb; a
noun-modifier link (``AN``: "coffee.s-AN-can.n") makes a compound noun "coffee can".
"""

from __future__ import annotations

import atexit
import importlib.util
import re
import sys
import threading
from collections import deque
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from tab import wordnet
from core.errors import LanguageToolMissing
from tab.lexicon import classifier_params

LINKGRAMMAR_DIR = Path("/usr/lib/python3/dist-packages/linkgrammar")
DEBIAN_PACKAGES = "link-grammar python3-link-grammar"
# The subscripts of Link Grammar's English dictionary (the letter after the word's dot):
# v verb, g gerund, w/q verbs taking clauses/questions; n/s/p/m/t/l/b nouns (s singular,
# p plural, m measures, t titles, l locations); a adjective, e adverb, r preposition or
# particle ("up.r", "forward.r"), j conjunction, d determiner.
_SUBSCRIPT_POS = {"v": "verb", "g": "verb", "w": "verb", "q": "verb",
                  "n": "noun", "s": "noun", "p": "noun", "m": "noun", "t": "noun", "l": "noun",
                  "a": "adjective", "e": "adverb", "r": "particle", "j": "conjunction", "d": "determiner",
                  "b": "noun"}
_GUESS = re.compile(r"\[[^\]]*\]")
_lock = threading.Lock()


def load_linkgrammar(folder: Path = LINKGRAMMAR_DIR):
    """The ``linkgrammar`` package in ``folder``, imported by location, its chatter silenced;
    ``LanguageToolMissing`` naming the Debian packages when it is not there."""
    init = folder / "__init__.py"
    if not init.is_file():
        raise LanguageToolMissing(f"the Link Grammar parser's Python binding is missing ({init}); install the "
                                  f"Debian packages {DEBIAN_PACKAGES} (apt-get install {DEBIAN_PACKAGES})")
    if "linkgrammar" in sys.modules:
        module = sys.modules["linkgrammar"]
    else:
        spec = importlib.util.spec_from_file_location("linkgrammar", init,
                                                      submodule_search_locations=[str(LINKGRAMMAR_DIR)])
        module = importlib.util.module_from_spec(spec)
        sys.modules["linkgrammar"] = module
        try:
            spec.loader.exec_module(module)
        except ImportError as exc:
            del sys.modules["linkgrammar"]
            raise LanguageToolMissing(f"cannot import the Link Grammar binding from {LINKGRAMMAR_DIR}: {exc}; "
                                      f"install the Debian packages {DEBIAN_PACKAGES}") from exc
    module.LG_Error.set_handler(_keep_errors_only)
    return module


@lru_cache(maxsize=1)
def _linkgrammar():
    return load_linkgrammar(LINKGRAMMAR_DIR)


_errors: deque[str] = deque(maxlen=20)  # the parser's latest error messages, for our own error texts


def _keep_errors_only(info, _data) -> None:
    if info.severity_label in ("Fatal", "Error"):
        _errors.append(info.text.strip())


# The binding's Dictionary.__del__ needs its C module: drop the cached dictionary at exit,
# before the interpreter tears modules down (else "Exception ignored in Dictionary.__del__").
atexit.register(lambda: _dictionary.cache_clear())


@lru_cache(maxsize=1)
def _dictionary():
    lg = _linkgrammar()
    dictionary = lg.Dictionary("en")
    if not dictionary:
        raise LanguageToolMissing(f"the Link Grammar English dictionary did not open ({'; '.join(_errors)}); "
                                  f"install the Debian package link-grammar")
    # max_parse_time is a safety net only: the work is bounded by the word cap and the null count
    strict = lg.ParseOptions(verbosity=0, linkage_limit=20, min_null_count=0, max_null_count=0, max_parse_time=10)
    robust = lg.ParseOptions(verbosity=0, linkage_limit=20, min_null_count=1,
                             max_null_count=classifier_params().max_unlinked_words, max_parse_time=10)
    return dictionary, strict, robust


@dataclass(frozen=True)
class Word:
    """One word of the linkage: its text, lemma, part of speech and whether the parser knew it."""

    index: int
    text: str
    lemma: str
    pos: str  # verb, noun, adjective, adverb, particle, determiner, conjunction, punctuation, other
    known: bool  # False: guessed by the parser (not in its English dictionary)


@dataclass(frozen=True)
class Parse:
    """A parsed command: its words (walls removed) and links as (left index, label, right index)."""

    text: str
    words: tuple[Word, ...]
    links: tuple[tuple[int, str, int], ...]
    null_count: int  # words the parser had to leave unlinked

    def linked(self, index: int, label_prefix: str) -> list[int]:
        """Indices of the words linked to word ``index`` by a link whose label starts with ``label_prefix``."""
        out = []
        for left, label, right in self.links:
            if label.startswith(label_prefix):
                if left == index:
                    out.append(right)
                elif right == index:
                    out.append(left)
        return out


def _split_word(raw: str) -> tuple[str, str, bool]:
    """``"tea.n-u"`` -> ("tea", "noun", True); ``"xqzv[?].v"`` -> ("xqzv", "verb", False);
    ``"[me]"`` (a word the parser left unlinked) -> ("me", "other", True); ``"[hlp]"`` -> ("hlp",
    "other", False): an unlinked word is known when the dictionary has it."""
    if len(raw) > 2 and raw.startswith("[") and raw.endswith("]"):
        text, pos, known = _split_word(raw[1:-1])
        return text, pos, known and (pos != "other" or not text.isalpha() or known_to_parser(text))
    known = "[" not in raw and ".#" not in raw
    plain = _GUESS.sub("", raw)
    if ".#" in plain:  # a spelling correction: "das.#this-p"
        plain = plain.split(".#")[0]
    text, dot, subscript = plain.rpartition(".")
    if not dot or not text:
        return plain, "other", known
    return text, _SUBSCRIPT_POS.get(subscript[:1], "other"), known


def _lemma(text: str, pos: str) -> str:
    word = text.lower()
    if pos == "verb":
        return wordnet.lemma(word, "v")
    if pos == "noun":
        return wordnet.lemma(word, "n")
    return word


def parse(text: str) -> Parse:
    """Parse one sentence (already checked by the caller: non-empty, short, plain characters).

    The first linkage of a parse linking every word; else of one leaving at most
    ``max_unlinked_words`` unlinked; else a ``Parse`` without words (no structure found).
    One parse at a time: the parser's dictionary is shared."""
    lg = _linkgrammar()
    dictionary, strict, robust = _dictionary()
    with _lock:
        sentence = lg.Sentence(text, dictionary, strict)
        try:
            linkages = sentence.parse()
            if len(linkages) == 0:
                linkages = sentence.parse(robust)
            linkage = next(iter(linkages), None)
        except lg.LG_TimerExhausted:
            linkage = None
        if linkage is None:
            return Parse(text, (), (), len(text.split()))
        clg = lg.Clinkgrammar
        raw_words = list(linkage.words())
        raw_links = [(clg.linkage_get_link_lword(linkage._obj, i), clg.linkage_get_link_label(linkage._obj, i),
                      clg.linkage_get_link_rword(linkage._obj, i)) for i in range(linkage.num_of_links())]
        null_count = sentence.null_count()
    keep = [i for i, w in enumerate(raw_words) if w not in ("LEFT-WALL", "RIGHT-WALL")]
    renumber = {old: new for new, old in enumerate(keep)}
    words = []
    for new, old in enumerate(keep):
        word_text, pos, known = _split_word(raw_words[old])
        if pos == "other" and not any(c.isalnum() for c in word_text):
            pos = "punctuation"
        words.append(Word(new, word_text, _lemma(word_text, pos), pos, known))
    links = tuple((renumber[a], label, renumber[b]) for a, label, b in raw_links if a in renumber and b in renumber)
    # a verb form a determiner introduces is a noun ("take the recycling out", "give me my
    # knitting": a gerund used as a noun), when WordNet has the form as one
    nominal = {b for a, label, b in links if label.startswith("D") and a < b and words[b].pos == "verb"
               and wordnet.reader().synsets(words[b].text.lower(), "n")}
    # ... and one modifying a noun after it ("the dining -A/AN- table", "pureed -A- dinner"): a modifier
    nominal |= {a for a, label, b in links if re.match(r"AN?(?![A-Z])", label) and a < b and words[a].pos == "verb"}
    for index in nominal:
        word = words[index]
        words[index] = Word(index, word.text, _lemma(word.text, "noun"), "noun", word.known)
    return Parse(text, tuple(words), links, null_count)


@dataclass(frozen=True)
class VerbPhrase:
    """A verb of the command, with its particle when it is a phrasal verb ("take up")."""

    index: int
    lemma: str
    particle: str | None

    @property
    def phrasal(self) -> str | None:
        return f"{self.lemma} {self.particle}" if self.particle else None


def verbs(parsed: Parse) -> list[VerbPhrase]:
    """The verbs in sentence order, each with its particle (a ``K`` link, or a particle word
    right after it that WordNet knows as a phrasal verb with it: "pick up")."""
    particles = classifier_params().particles
    out: list[VerbPhrase] = []
    for word in parsed.words:
        if word.pos != "verb" and not _unlinked_carried_verb(parsed, word):
            continue
        if word.text.lower() in particles and _particle_of_previous(parsed, word, out):
            # "go down the stairs", "help me up": the parser may tag the particle a verb
            # ("down.v": to drink down); it belongs to the verb before it
            continue
        particle = None
        for other in parsed.linked(word.index, "K"):
            if other > word.index and parsed.words[other].text.lower() in particles:
                particle = parsed.words[other].text.lower()
        nxt = word.index + 1
        if particle is None and nxt < len(parsed.words) and parsed.words[nxt].text.lower() in particles:
            if wordnet.is_verb(f"{word.lemma} {parsed.words[nxt].text.lower()}"):
                particle = parsed.words[nxt].text.lower()
        if particle is None and nxt + 1 < len(parsed.words) and nxt in parsed.linked(word.index, "O") \
                and parsed.words[nxt + 1].text.lower() in particles \
                and wordnet.is_verb(f"{word.lemma} {parsed.words[nxt + 1].text.lower()}"):
            particle = parsed.words[nxt + 1].text.lower()  # the particle after a one-word object: "get me up"
        out.append(VerbPhrase(word.index, word.lemma if word.pos == "verb" else wordnet.lemma(word.text.lower(), "v"),
                              particle))
    return out


_OBJECT_PRONOUNS = frozenset("me us him her them".split())  # closed class


def _unlinked_carried_verb(parsed: Parse, word: Word) -> bool:
    """A word the parser left unlinked right after "VERB me", "me" the verb's object ("help me
    hobble over to the window": "hobble" links nothing), that WordNet's tagged corpus uses as a verb more than as a
    noun: the bare infinitive the verb carries."""
    at = word.index
    if word.pos != "other" or at < 2 or parsed.words[at - 2].pos != "verb" \
            or parsed.words[at - 1].text.lower() not in _OBJECT_PRONOUNS or at - 1 not in parsed.linked(at - 2, "O") \
            or any(at in (left, right) for left, _, right in parsed.links):
        return False
    wn, text = wordnet.reader(), word.text.lower()
    as_verb = sum(lem.count() for s in wn.synsets(text, "v") for lem in s.lemmas() if lem.name().lower() == wordnet.lemma(text, "v"))
    as_noun = sum(lem.count() for s in wn.synsets(text, "n") for lem in s.lemmas() if lem.name().lower() == wordnet.lemma(text, "n"))
    return bool(wn.synsets(text, "v")) and as_verb >= as_noun


def _particle_of_previous(parsed: Parse, word: Word, found: list[VerbPhrase]) -> bool:
    """True when ``word`` (a particle tagged verb) follows a verb of ``found`` at most one word
    (its object pronoun: "help me up") away; the pair becomes that verb's phrasal verb when
    WordNet has it as one unit ("go down" -> go_down)."""
    if not found or word.index - found[-1].index > 2:
        return False
    previous = found[-1]
    particle = word.text.lower()
    if previous.particle is None and word.index - previous.index == 1 and wordnet.is_verb(f"{previous.lemma} {particle}"):
        found[-1] = VerbPhrase(previous.index, previous.lemma, particle)
    return True


def particle_indices(parsed: Parse) -> set[int]:
    """Indices of the words that are particles of phrasal verbs (not adverb clues)."""
    out = set()
    for verb in verbs(parsed):
        if verb.particle:
            following = [i for i in range(verb.index + 1, len(parsed.words))
                         if parsed.words[i].text.lower() == verb.particle]
            out.add(following[0])
    return out


def nouns(parsed: Parse) -> list[tuple[int, str]]:
    """The nouns as (index of the head, lemma), a compound noun as one ("coffee can"): the
    words joined to a head noun by ``AN`` links (noun modifiers) precede it in the compound."""
    skip = classifier_params().not_clues
    modifiers: dict[int, list[int]] = {}
    is_modifier = set()
    for left, label, right in parsed.links:
        if label.startswith("AN") and left < right:
            modifiers.setdefault(right, []).append(left)
            is_modifier.add(left)
    out = []
    for word in parsed.words:
        if word.pos != "noun" or word.index in is_modifier or word.lemma in skip:
            continue
        parts = [parsed.words[i].text.lower() for i in sorted(_modifier_chain(word.index, modifiers))]
        out.append((word.index, " ".join(parts + [word.lemma])))
    return out


def _modifier_chain(head: int, modifiers: dict[int, list[int]]) -> set[int]:
    seen, todo = set(), list(modifiers.get(head, ()))
    while todo:
        index = todo.pop()
        if index not in seen:
            seen.add(index)
            todo.extend(modifiers.get(index, ()))
    return seen


def of_phrases(parsed: Parse) -> list[tuple[str, str]]:
    """(container, content) noun lemmas of each "X of Y" ("a can of soda" -> ("can", "soda")):
    an ``OF`` or ``M`` link from the noun X to "of", a ``J`` link from "of" to the noun Y."""
    heads = dict(nouns(parsed))
    out = []
    for left, label, right in parsed.links:
        if label.startswith(("OF", "M")) and left in heads and parsed.words[right].text.lower() == "of":
            for other in parsed.linked(right, "J"):
                if other > right and other in heads:
                    out.append((heads[left], heads[other]))
    return out


@lru_cache(maxsize=8192)
def known_to_parser(word: str) -> bool:
    """Whether the parser's English dictionary has ``word`` (spelled so, in lower case)."""
    lg = _linkgrammar()
    dictionary, _, _ = _dictionary()
    with _lock:
        return lg.Clinkgrammar.dictionary_lookup_list(dictionary._obj, word.lower()) is not None


def carriers(parsed: Parse) -> set[int]:
    """Indices of the verbs that govern an infinitive verb (an ``I`` link to a later verb:
    "could -I- help", "help -I- walk", "need -IV- stand"): they carry that verb's task. A verb
    without an object whose "to"-infinitive the parser read as a purpose ("want -MVi- to -I-
    lie": in order to, as it does before a full stop) carries it too: nothing else is its task."""
    out = set()
    objects = {left for left, label, right in parsed.links if label.startswith("O") and left < right}
    for left, label, right in parsed.links:
        if label.startswith("I") and left < right and parsed.words[left].pos == "verb" \
                and parsed.words[right].pos == "verb":
            out.add(left)
        elif label.startswith("MVi") and left < right and left not in objects and parsed.words[left].pos == "verb" \
                and any(parsed.words[v].pos == "verb" for v in parsed.linked(right, "I") if v > right):
            out.add(left)
    return out
