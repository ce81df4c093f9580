# The ask-back dialogue (tab/dialogue.py): how a question's answer is read. General English.

# An answer that fits no option gets the question again at most this many times; then the
# command ends UNRESOLVED with the reason.
max_reasks: 2

# Ordinal answers ("the second", "number 3", "the last one"): word -> position (1-based; -1 last).
# Digits count ("number 2"); the cardinal words do not ("the red one" is no position).
ordinals: {first: 1, "1st": 1, "1": 1, second: 2, "2nd": 2, "2": 2, third: 3, "3rd": 3, "3": 3,
           fourth: 4, "4th": 4, "4": 4, fifth: 5, "5th": 5, "5": 5, sixth: 6, "6th": 6, "6": 6, last: -1, final: -1}

# The basic colour terms of English (Berlin and Kay) with a prototype in RGB 0..1: an item's
# colour (the scene's RGB) is called by the nearest prototype.
colours:
  red: [0.8, 0.1, 0.1]
  orange: [1.0, 0.55, 0.1]
  yellow: [0.95, 0.85, 0.1]
  green: [0.2, 0.6, 0.25]
  blue: [0.15, 0.3, 0.8]
  purple: [0.5, 0.2, 0.6]
  pink: [1.0, 0.6, 0.75]
  brown: [0.5, 0.3, 0.12]
  black: [0.05, 0.05, 0.05]
  white: [0.95, 0.95, 0.95]
  grey: [0.5, 0.5, 0.5]
  gray: [0.5, 0.5, 0.5]

# How many classes of the nearest kind are named when an object is not in the store.
nearest_kinds: 3
