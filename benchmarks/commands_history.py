"""The rule classifier of earlier commits on today's labelled development sets (issue 31).

The rules learn nothing, so leaving a set out says nothing about them; the honest proxy of
their transfer is their accuracy on a set before any rule was written against it. Each commit
named is exported (``git archive``) into a temporary folder and its ``tab.classify`` scores
``commands.yaml``, set A and set B of this checkout, in a child process (imports of two
versions never mix). The frozen blind set is never read.

``--learned``: the learned final stage of this checkout (``tab/features.py``, ``tab/learned.py``)
over the rules of that commit, fitted on two sets and scored on the third: how much a learned
stage adds on a set those rules were never written against (set B for 76ad2ef, sets A and B for
c52b3df). Features of that commit's classifications: its verbs from a parse of the sentence
(older classifications do not carry ``parsed_verbs``).

    PYTHONPATH=. .venv/bin/python benchmarks/commands_history.py c52b3df 76ad2ef
    PYTHONPATH=. .venv/bin/python benchmarks/commands_history.py --learned c52b3df 76ad2ef
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
SETS = [HERE / "data" / "commands.yaml", HERE / "data" / "commands_dev_2026-12-25.yaml",
        HERE / "data" / "commands_dev_b_2026-12-25.yaml"]
_SCORE = """
import sys, yaml
from tab import classify, CommandError
for path in sys.argv[1:]:
    commands = yaml.safe_load(open(path, encoding="utf-8"))["commands"]
    right = 0
    for command in commands:
        try:
            right += classify(command["text"]).category == command["category"]
        except CommandError:
            pass
    print(path.rsplit("/", 1)[-1], len(commands), round(right / len(commands), 4), flush=True)
"""

_FEATURES = """
import json, re, sys, yaml
import tab.lexicon as lexicon
if not hasattr(lexicon, "load_data"):  # older commits read their YAML files inline
    lexicon.load_data = lambda name: yaml.safe_load((lexicon.DATA_DIR / name).read_text(encoding="utf-8"))
sys.path.insert(0, sys.argv[1])
import features_here
from tab import classify, CommandError
from tab.parse import parse, verbs
out = {}
for path in sys.argv[2:]:
    rows = []
    for command in yaml.safe_load(open(path, encoding="utf-8"))["commands"]:
        try:
            result = classify(command["text"])
        except CommandError:
            rows.append([None, "refused", command["category"]])
            continue
        if not hasattr(result, "parsed_verbs"):
            sentence = re.split(r"(?<=[.?!])\\s+", command["text"].strip())[0]
            parsed = parse(sentence)
            object.__setattr__(result, "parsed_verbs",
                               tuple(v.phrasal or v.lemma for v in verbs(parsed)) if parsed.words else None)
        rows.append([features_here.features(result), result.category, command["category"]])
    out[path.rsplit("/", 1)[-1]] = rows
print(json.dumps(out))
"""


def _export(commit: str, folder: str) -> None:
    repo = HERE.parent
    if subprocess.run(["git", "-C", str(repo), "cat-file", "-e", f"{commit}^{{commit}}"]).returncode:
        raise SystemExit(f"unknown commit {commit!r}")
    archive = subprocess.run(["git", "-C", str(repo), "archive", commit], check=True, capture_output=True)
    subprocess.run(["tar", "-x", "-C", folder], input=archive.stdout, check=True)


def _child(folder: str, script: str, *args: str) -> str:
    done = subprocess.run([sys.executable, "-c", script, *args], cwd=folder, capture_output=True, text=True,
                          env={"PYTHONPATH": folder, "PATH": "/usr/bin:/bin", "HOME": str(Path.home())})
    if done.returncode:
        raise SystemExit(f"{folder}: the classifier failed: {done.stderr.strip()[-500:]}")
    return done.stdout


def learned_at(commit: str) -> str:
    """This checkout's learned stage over ``commit``'s rules, each set left out in turn."""
    from tab.learned import fit

    with tempfile.TemporaryDirectory(prefix="commands_history_") as folder:
        _export(commit, folder)
        shutil.copy(HERE.parent / "tab" / "data" / "learned.yaml", Path(folder) / "tab" / "data" / "learned.yaml")
        extra = Path(folder) / "_here"
        extra.mkdir()
        shutil.copy(HERE.parent / "tab" / "features.py", extra / "features_here.py")
        rows = json.loads(_child(folder, _FEATURES, str(extra), *map(str, SETS)))
    lines = []
    for held_out in rows:
        train = [(f, y) for name, rs in rows.items() if name != held_out for f, _, y in rs if f is not None]
        model = fit([f for f, _ in train], [y for _, y in train])
        test = rows[held_out]
        rules = sum(rule == y for _, rule, y in test) / len(test)
        learned = sum(f is not None and model.predict(f)[0] == y for f, _, y in test) / len(test)
        lines.append(f"{held_out}: rules {rules:.4f}, with the learned stage fitted on the other two {learned:.4f}")
    return "\n".join(lines) + "\n"


def score_at(commit: str) -> str:
    with tempfile.TemporaryDirectory(prefix="commands_history_") as folder:
        _export(commit, folder)
        return _child(folder, _SCORE, *map(str, SETS))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("commits", nargs="+", help="commits whose rule classifier to score")
    parser.add_argument("--learned", action="store_true", help="this checkout's learned stage over those rules")
    args = parser.parse_args()
    for commit in args.commits:
        print(f"== {commit}")
        print((learned_at if args.learned else score_at)(commit), end="")


if __name__ == "__main__":
    main()
