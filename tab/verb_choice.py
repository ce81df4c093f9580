"""Which verb of a parsed command names its task: the content verbs (no light or carrier
verb), the first in Table 3.1 (stage "table"), else the first WordNet maps to a table verb
(stages "phrasal" and "wordnet"), with the reason when none does. Used by ``tab.classify``."""

from __future__ import annotations

from tab import frames, stages, wordnet
from tab.lexicon import ClassifierParams, VerbTable
from tab.parse import Parse, VerbPhrase


def content_verbs(found: list[VerbPhrase], carrying: set[int], params: ClassifierParams) -> list[VerbPhrase]:
    """The content verbs: not light, not carrying another verb; a carrier with a particle that
    WordNet has as one verb ("go down", "get up") is a verb of its own."""
    out = []
    for verb in found:
        if verb.lemma in params.light_verbs and not verb.particle:
            continue
        if (verb.lemma in params.carrier_verbs or verb.index in carrying) and not verb.particle:
            continue
        out.append(verb)
    return out


def table_verb(parsed: Parse, found: list[VerbPhrase], carrying: set[int], table: VerbTable,
                params: ClassifierParams):
    """Stage "table" (the thesis's): (table verb, None, steps, phrase) for the first content verb
    in Table 3.1, the phrasal verb first ("sit down" as a unit, then "sit"); else None."""
    for verb in content_verbs(found, carrying, params):
        if verb.phrasal and verb.phrasal not in table.vectors and wordnet.is_verb(verb.phrasal) \
                and stages.object_of(parsed, verb.index) is None and not frames.particle_object(parsed, verb) \
                and not wordnet.shares_sense(verb.phrasal, frozenset(table.senses)):
            # an intransitive phrasal verb WordNet has as one unit ("move on", "stand by") is not
            # its head, unless it is a sense of a table verb ("sit down", "stand up"); with an
            # object ("take the bin out") the particle only says where the object goes
            continue
        for form in (verb.phrasal, verb.lemma, _compound_head(verb.lemma)):
            if form in table.vectors:
                head = (f" (the head of the compound {verb.lemma!r})",) if form != verb.lemma and "-" in verb.lemma else ("",)
                return form, None, (f"table: the verb {form!r} is in Table 3.1{head[0]}",), verb
    return None


def _compound_head(lemma: str) -> str | None:
    """English compounds are right-headed: "spoon-feed" is a way to feed."""
    return lemma.rsplit("-", 1)[-1] if "-" in lemma else None


def mapped_verb(parsed: Parse, found: list[VerbPhrase], carrying: set[int], table: VerbTable,
                 params: ClassifierParams):
    """Stages "phrasal" and "wordnet": the first content verb WordNet maps to a table verb from
    its dominant senses (a phrasal verb as one WordNet unit first: get_up, lie_down), with the
    self-motion senses when the verb moves the user's body; a reason string when none does."""
    sense = stages.sense_params()
    candidates = content_verbs(found, carrying, params)
    base = tuple(sorted(table.senses.items()))
    for verb in candidates:
        senses = base + tuple(sorted(sense.self_motion.items())) if stages.motion_allowed(parsed, verb, table) else base
        for form in (verb.phrasal, verb.lemma):
            if not form or (form == verb.lemma and verb.phrasal and wordnet.is_verb(verb.phrasal)
                            and not frames.physical_path(parsed, verb.index, verb.particle)):
                # a phrasal verb WordNet knows is read as one unit, not as its head alone, unless
                # the head moves along a physical path ("step down from the curb")
                continue
            if form == verb.lemma and form in table.vectors:  # "take me up to bed": 'take up' maps nowhere
                return form, verb.phrasal, (f"phrasal: {verb.phrasal!r} reaches no table verb; along a physical path "
                                            f"its head {form!r} is the verb of Table 3.1",), verb
            mapping = wordnet.nearest_sense(form, senses, max_depth=params.wordnet_max_depth,
                                            max_synsets=params.wordnet_max_synsets,
                                            dominant_fraction=sense.dominant_fraction)
            if mapping is not None:
                step = "a synonym" if mapping.depth == 0 else f"{mapping.depth} hypernym step(s)"
                unit = [f"phrasal: {form!r} is one WordNet verb ({form.replace(' ', '_')})"] if form == verb.phrasal else []
                own = ", ".join(sorted(k for k, v in table.senses.items() if v == mapping.known))
                motion = (f" (self-motion, as {mapping.known!r} ({own}): the user's body moves)"
                          if mapping.synset in sense.self_motion else "")
                return mapping.known, form, (*unit, f"wordnet: the verb {form!r} is not in Table 3.1; WordNet maps "
                                             f"it to {mapping.known!r} ({step}, synset {mapping.synset}){motion}"), verb
    motion = tuple(sorted(sense.self_motion.items()))
    for verb in found:  # no content verb: a carrier that is itself a self-motion ("I'd like to go upstairs")
        if verb in candidates or verb.lemma in params.light_verbs or not stages.motion_allowed(parsed, verb, table) \
                or verb.index in carrying:  # "I'm going to sneeze": a "go" carrying a verb is no motion
            continue
        mapping = wordnet.nearest_sense(verb.lemma, motion, max_depth=0, max_synsets=params.wordnet_max_synsets,
                                        dominant_fraction=sense.dominant_fraction)
        if mapping is not None and mapping.synset in {s for s, _ in _dominant_names(verb.lemma, sense)}:
            return mapping.known, verb.lemma, (f"wordnet: no other verb; {verb.lemma!r} itself is a self-motion "
                                               f"({mapping.synset}, its dominant sense), as {mapping.known!r}",), verb
    if not found:
        return "no verb in the command"
    content = [v for v in found if v.lemma not in params.light_verbs]
    if not content:
        return (f"no usable verb: only {', '.join(repr(v.lemma) for v in found)}, which name no task "
                f"(light_verbs in tab/data/classifier.yaml)")
    if not candidates:
        return (f"no usable verb: only {', '.join(repr(v.lemma) for v in content)}, which carry another verb "
                f"(carrier_verbs in tab/data/classifier.yaml)")
    names = ", ".join(repr(v.phrasal or v.lemma) for v in candidates)
    return (f"no usable verb: {names} not in Table 3.1, and WordNet reaches no sense of a table verb within "
            f"{params.wordnet_max_depth} hypernym levels of its dominant senses (far from every table verb)")


def _dominant_names(lemma: str, sense: stages.SenseParams) -> list[tuple[str, str]]:
    return [(s.name(), lemma) for s in wordnet.dominant_senses(lemma, "v", sense.dominant_fraction)]
