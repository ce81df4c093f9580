"""Linguistic features of a classified command, for the learned final stage (``tab/learned.py``).

Every feature is general: a category, a score, a stage's name, a WordNet lexicographer file or
a WordNet synset high in a hypernym chain, or a closed-class grammatical cue (negation, the
speaker, a question). No feature is a content word's identity, so what the model learns from
one set of phrasings can carry to phrasings nobody wrote yet (issue 31).

* ``rule:<category>`` the rule classifier's answer (the thesis's Table 3.1 stage and the
  stages after it), ``cos:<category>`` Table 3.1's cosine scores of the verb used,
  ``step:<name>`` / ``last:<name>`` the named stages of its ``reason``;
* the governing verb (the command's own verb, as a phrasal unit when WordNet has one):
  ``vlex:<lexname>`` and ``vhyp:<synset>`` for the top ``verb_depth`` synsets of its dominant
  sense's hypernym chain, ``vphrasal``;
* the object noun (the first noun clue): ``nlex:<lexname>``, ``nhyp:<synset>`` for the
  synsets at depths ``noun_depths`` from WordNet's root, ``ncol:<noun>`` its column of Table
  3.1 (the anchors of ``tab/data/senses.yaml``);
* cues from closed classes: ``neg``, ``speaker``, ``addressee``, ``question``, ``no_verb``.
"""

from __future__ import annotations

import re
from functools import lru_cache

from tab import wordnet
from tab.lexicon import load_data, verb_table

FEATURE_SET = "knowplan-command-features-1"  # bump when a feature's meaning changes: old models are refused
_WORD = re.compile(r"[a-z]+(?:'[a-z]+)?|n't")


@lru_cache(maxsize=1)
def _cues() -> dict:
    return load_data("learned.yaml")["features"]


def features(result) -> dict[str, float]:
    """The feature vector (name -> value) of one rule ``Classification``."""
    cues = _cues()
    out: dict[str, float] = {f"rule:{result.category}": 1.0}
    for category, score in (result.similarity or {}).items():
        out[f"cos:{category}"] = round(float(score), 6)
    names = [step.split(":", 1)[0].strip() for step in result.steps] or [result.reason.split(":", 1)[0].strip()]
    for name in names:
        if name and len(name) <= 24 and " " not in name:
            out[f"step:{name}"] = 1.0
    if names and names[-1] and " " not in names[-1]:
        out[f"last:{names[-1]}"] = 1.0
    if result.mapped_from:
        out["mapped"] = 1.0
    verb = result.mapped_from or result.verb
    if verb:
        out.update(_verb_features(verb, int(cues["verb_depth"])))
    else:
        out["no_verb"] = 1.0
    head = next((n for n in result.clues.nouns if n.split()[-1] not in cues["speaker"]), None)
    if head:
        out.update(_noun_features(head.split()[-1], tuple(cues["noun_depths"])))
    for noun in result.clues.nouns:
        if noun.split()[-1] not in cues["speaker"]:
            out.update({f"any_{k}": 1.0 for k in _noun_features(noun.split()[-1], tuple(cues["noun_depths"]))
                        if k.startswith(("nlex:", "ncol:"))})
    out.update(_sentence_cues(result, cues))
    return out


def _sentence_cues(result, cues: dict) -> dict[str, float]:
    """Closed-class cues of the words as typed, and the WordNet files of every verb of the parse."""
    out: dict[str, float] = {}
    text = result.text
    words = _WORD.findall(text.lower())
    for name in ("negation", "speaker", "addressee", "question_words", "carriers"):
        if any(w in cues[name] for w in words):
            out[name] = 1.0
    if words and words[0] in cues["question_words"]:
        out["wh_first"] = 1.0
    if words and words[0] in cues["auxiliaries"]:
        out["aux_first"] = 1.0
    pairs = set(zip(words, words[1:]))
    if any(a in cues["path_words"] and b in cues["speaker"] for a, b in pairs) or \
            any(w in cues["speaker_place"] for w in words):
        out["speaker_goal"] = 1.0
    if text.rstrip().endswith("?"):
        out["question"] = 1.0
    for verb in result.parsed_verbs or ():
        if (lexname := _verb_lexname(verb)) is not None:
            out[f"any_vlex:{lexname}"] = 1.0
    if result.parsed_verbs == ():
        out["verbless"] = 1.0
    return out


@lru_cache(maxsize=4096)
def _verb_lexname(verb: str) -> str | None:
    """The WordNet file of the dominant sense of ``verb`` (a phrasal unit, else its head)."""
    senses = _dominant(verb, "v") or _dominant(verb.split()[0], "v")
    return senses[0].lexname() if senses else None


def _dominant(word: str, pos: str) -> list:
    from tab.stages import sense_params

    return wordnet.dominant_senses(word, pos, sense_params().dominant_fraction)


@lru_cache(maxsize=4096)
def _verb_features(verb: str, depth: int) -> dict[str, float]:
    senses = _dominant(verb, "v")
    out: dict[str, float] = {"vphrasal": 1.0} if " " in verb and senses else {}
    if not senses:
        return {"vunknown": 1.0}
    sense = senses[0]
    out[f"vlex:{sense.lexname()}"] = 1.0
    path = min(sense.hypernym_paths(), key=lambda p: (len(p), [s.name() for s in p]))
    for synset in path[:depth]:
        out[f"vhyp:{synset.name()}"] = 1.0
    return out


@lru_cache(maxsize=4096)
def _noun_features(noun: str, depths: tuple[int, ...]) -> dict[str, float]:
    from tab.stages import column_categories

    senses = _dominant(noun, "n")
    if not senses:
        return {"nunknown": 1.0}
    sense = senses[0]
    out = {f"nlex:{sense.lexname()}": 1.0}
    for path in sense.hypernym_paths():
        for at in depths:
            if at < len(path):
                out[f"nhyp:{path[at].name()}"] = 1.0
    for category in column_categories(noun, verb_table())[0]:
        out[f"ncol:{category}"] = 1.0
    return out
