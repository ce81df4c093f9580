"""The classification's explanation does not depend on the interpreter's hash seed: nltk keeps a
synset's hypernyms in a set, and the first anchor reached names the noun's category."""

import os
import subprocess
import sys

from core.paths import REPO_ROOT

SCRIPT = ("from tab import classify; r = classify('Scissors, please!'); "
          "print(r.category); print(r.reason)")


def _classified_under(hash_seed: str) -> str:
    env = {**os.environ, "PYTHONHASHSEED": hash_seed, "PYTHONPATH": str(REPO_ROOT)}
    done = subprocess.run([sys.executable, "-c", SCRIPT], env=env, cwd=REPO_ROOT, capture_output=True,
                          text=True, timeout=120, check=True)
    return done.stdout


def test_the_reason_is_the_same_under_two_hash_seeds_that_used_to_differ():
    first, second = _classified_under("0"), _classified_under("2")
    assert first.splitlines()[0] == "pass"
    assert first == second
