# The learned final stage of the command classifier (tab/features.py, tab/learned.py, issue 31).
# General English only: closed-class words and depths in WordNet, nothing about one scene or set.
features:
  verb_depth: 3                  # the top synsets of the verb's hypernym chain (from WordNet's root)
  noun_depths: [2, 3, 4, 5, 6]   # depths from WordNet's root of the object noun's hypernym synsets
  negation: [not, "n't", never, "don't", "can't", "won't", "didn't", "doesn't", "shouldn't", "couldn't"]
  speaker: [i, me, my, we, us, our, "i'd", "i'm", "i'll", "i've"]
  addressee: [you, your, "you'd", "you're"]
  question_words: [what, who, when, where, why, how, which]
  auxiliaries: [is, are, was, were, do, does, did, have, has]
  carriers: [help, assist]   # the carrier verbs of the thesis's tasks ("help me ...")
  path_words: [to, towards, toward, over]
  speaker_place: [here]
model:
  file: command_model.json       # in tab/data/, written by `python -m tab.learned --retrain`
  C: 1.0                         # inverse L2 strength of the logistic regression
  max_iter: 2000                 # lbfgs iterations (a work limit)
  seed: 0
  # the training sets, relative to the repository root
  training: [benchmarks/data/commands.yaml, benchmarks/data/commands_dev_2026-12-25.yaml,
             benchmarks/data/commands_dev_b_2026-12-25.yaml]
  # hybrid: the model overrides the rules only when its probability is at least this
  override_probability: 0.0
