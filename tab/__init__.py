"""Spoken commands to goals: the verb-based task classifier, grounding, the Test Action Bank
and a simulated user who answers test actions (seed 000).

``classify(text)`` gives a command's task category (pass, move, feed, support) from its
verb's feature vector (Table 3.1); ``ground(classification, kb)`` resolves its nouns
to KB instances; ``goal_for(grounding)`` writes the PDDL goal of an unambiguous grounding.

>>> from tab import classify
>>> result = classify("please pass me a cup of tea")
>>> result.category, result.verb, result.clues.nouns
('pass', 'pass', ('cup', 'tea'))
>>> round(result.similarity["feed"], 6)
0.755929
>>> result = classify("hello robot")
>>> result.steps[0], result.steps[-1].startswith("learned: unclassified")
('rejected: no verb in the command', True)

The last step is always the learned final stage (``tab/learned.py``) over the rules' answer.

Needs the Debian packages link-grammar, python3-link-grammar and wordnet-base (the Makefile
installs them); the first call loads the parser's dictionary and WordNet's index (~3-10 s).
"""

from tab.bank import Retrieval, TestActionBank
from tab.classify import UNCLASSIFIED, Classification, Clues, classify
from core.errors import CommandError, GroundingError, LanguageDataError, LanguageToolMissing
from tab.ground import Candidate, Grounding, goal_for, ground
from tab.simulated_user import SimulatedUser, UserResponse

__all__ = [
    "UNCLASSIFIED", "Candidate", "Classification", "Clues", "CommandError", "Grounding", "GroundingError",
    "LanguageDataError", "LanguageToolMissing", "Retrieval", "SimulatedUser", "TestActionBank", "UserResponse",
    "classify", "goal_for", "ground",
]
