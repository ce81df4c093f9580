# Tunables of the task classifier (tab/classify.py) and the parser (tab/parse.py).

# The longest command accepted, in characters: a spoken command is a sentence; a
# longer text raises tab.errors.CommandError naming this cap (a 10,000-character text
# must not reach the parser, whose work grows with the sentence length).
max_command_chars: 300
# ... and the most words: the parser's work grows fast with the words it may leave unlinked.
max_command_words: 40
# A sentence the parser cannot link whole is parsed again leaving at most this many words
# unlinked (the parser's null count); none such: no structure, unclassified.
max_unlinked_words: 4

# Two categories whose cosine similarities lie within this margin of the best one make
# the classification ambiguous (Classification.ambiguous_between).
ambiguity_margin: 0.05

# WordNet mapping of a verb missing from Table 3.1: breadth-first over its synsets,
# then their hypernyms, up to this many hypernym levels; the first synset that is a sense
# of a table verb (wordnet_senses in verbs.yaml) wins. Two levels: "pick up" -> raise ->
# move (cause to move); further up, everything is a way "to give" or "to move".
wordnet_max_depth: 2
# At most this many synsets are visited in all (bounds the search on very polysemous verbs).
wordnet_max_synsets: 200

# A command's text is made of these characters only: letters of any script, digits,
# white space and the punctuation of a written-down spoken sentence. Anything else
# (brackets, semicolons, quotes other than the apostrophe, backslashes) raises
# tab.errors.CommandError naming the character. The inverted marks open a Spanish
# question or exclamation ("¿Dónde está el baño?"): foreign text is unclassified, not refused.
allowed_punctuation: ".,?!'-¿¡"

# More than this fraction of words unknown to the parser's English dictionary: the
# command is not English and stays unclassified.
max_unknown_word_fraction: 0.5

# Verbs that carry another verb rather than the task ("help me walk", "could you pass",
# "would you mind taking", "let us take", "please"): the classifier skips them and uses the
# verb they carry; alone ("help me") they give no usable verb. Besides these, any verb
# linked to an infinitive it governs ("I need to stand up": need -I- stand) carries it.
carrier_verbs: [help, let, could, can, would, will, shall, should, may, might, must, mind, please,
                go, come, try]

# Verbs with no task of their own (the copula, light verbs): "where is the kitchen",
# "I have a cup" name no action to classify.
light_verbs: [be, do, have, seem, become]


# Particles that make a phrasal verb with the verb they follow ("take up", "put down",
# "pick up"); the phrasal verb is looked up first, then its head verb.
particles: [up, down, back, over, out, "off", away, in, "on", around, by, through]  # quoted: YAML reads bare on/off as booleans

# Words that are never clue nouns (pronouns the parser may tag as nouns, fillers).
not_clues: [me, us, you, him, her, them, it, i, we, my, your, our, his, their, its, mine, yours, please, something, thing, things, one, bit]

# Categories whose task brings an object somewhere, so grounding's goal is (on OBJECT PLACE);
# "support" moves the user, not an object.
object_categories: [pass, move, feed]

# The ontology classes under which grounding looks for the command's object and place.
item_root: Item
furniture_root: Furniture

# Spoken contractions written as heard, read as their words before parsing (the parser's
# dictionary has none of them): "I wanna get up", "gimme the mug".
informal_spellings:
  wanna: want to
  gonna: going to
  gotta: have to
  gimme: give me
  lemme: let me
  gotcha: got you
  outta: out of
  kinda: kind of
  # the text-message spellings of "please" and "you"
  plz: please
  pls: please
  u: you
