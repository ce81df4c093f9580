"""Which content words of a labelled command set appear in the other development sets (issue 31).

Set C (``commands_dev_c_2026-12-25.yaml``) was written to measure transfer: its verbs and nouns
should appear in none of ``commands.yaml``, set A and set B. This prints, for the set named, the
words (as typed, or their WordNet verb or noun lemma) that some other set also has and that
WordNet knows as a verb or a noun, with how often; closed-class words are left out. The frozen
blind set is never read here.

    PYTHONPATH=. .venv/bin/python benchmarks/commands_novelty.py benchmarks/data/commands_dev_c_2026-12-25.yaml
"""

from __future__ import annotations

import argparse
import re
from collections import Counter
from pathlib import Path

import yaml

from tab.wordnet import reader

HERE = Path(__file__).resolve().parent
OTHERS = [HERE / "data" / name for name in
          ("commands.yaml", "commands_dev_2026-12-25.yaml", "commands_dev_b_2026-12-25.yaml")]
CLOSED = frozenset("a an the me my i you your it to of on in for with and or please could would can will be is are "
                   "am do don't some that this these those up down out off over here there now just so i'd i'm it's "
                   "you'd let us our we he she him her his them they at from by as into onto not no".split())


def words_of(path: Path) -> list[str]:
    return [w for c in yaml.safe_load(path.read_text(encoding="utf-8"))["commands"]
            for w in re.findall(r"[a-z']+", c["text"].lower())]


def overlap(path: Path) -> Counter:
    wn = reader()

    def forms(word: str) -> set[str]:
        return {word, wn.morphy(word, "v") or word, wn.morphy(word, "n") or word}

    seen = set().union(*(forms(w) for other in OTHERS if other.resolve() != path.resolve() for w in words_of(other)))
    return Counter(w for w in words_of(path) if w not in CLOSED and forms(w) & seen
                   and (wn.synsets(w, "v") or wn.synsets(w, "n")))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("path", type=Path)
    args = parser.parse_args()
    if "frozen" in args.path.name:
        parser.error("the frozen blind set is never read here")
    shared = overlap(args.path)
    print(f"{len(shared)} content words shared with the other sets:")
    print(", ".join(f"{w} {n}" for w, n in shared.most_common()))


if __name__ == "__main__":
    main()
