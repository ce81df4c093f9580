# The WordNet senses of the classifier's later stages (tab/stages.py), after the Table 3.1
# cosine of the thesis (tab/classify.py). Synset names are WordNet 3.0 (Debian wordnet-base).
# General English, nothing about one scene or one benchmark set.

# Rejection by sense distance: a verb the table lacks reaches a table verb through hypernyms
# only from its dominant senses, those tagged at least this fraction as often as its most
# frequent sense (WordNet's SemCor counts). Synonyms (the verb a lemma of a table sense) count
# in any sense.
dominant_sense_fraction: 0.2

# Self-motion: the user's own body moves (the support task, section 3.1.2: walk, stand up,
# sit down, go upstairs). A verb used without an object (or whose object is a place the body
# moves on: "climb the stairs") that reaches one of these senses is the table verb given.
self_motion_senses:
  travel.v.01: walk            # change location: go down, climb, step
  change_posture.v.01: stand   # get up, lie down, sit up
  move.v.03: walk              # move so as to change position: get out (of the chair)

# A desire or permission construction around an object ("I'd like a mug", "may I have the
# soup", "can I get a coffee can", "I'll have the tea"): the speaker is the verb's subject and
# the verb has a dominant sense that is, or is within desire_max_depth steps below, one of
# desire_senses; or one of acquire_senses under a modal (may, can, could, will). The speaker
# asks to be given the object: pass, or feed when the object is food or drink (Table 3.1's
# need/feed columns). The stage comes before the table's: "I need the tea box" asks for a box,
# though Table 3.1 files "need" under feed ("I need some water": the water's column gives feed).
desire_senses: [desire.v.01, like.v.05, want.v.02]  # want.v.02: "have need of" ("I need the tea box")
# ... these only under a modal: "I would like the mug", "I'd love a drink", "may I have the
# soup", "can I get a can" ask; "I like dogs", "I have a cup" state.
acquire_senses: [like.v.02, like.v.03, love.v.01, love.v.02, get.v.01, have.v.01, receive.v.01, obtain.v.01]
desire_max_depth: 0

# The speaker, as subject, object or recipient: a closed class of English pronouns.
speaker_words: [i, we, me, us]
# Words after "help me" that send the user somewhere (the user's body moves: support).
path_words: [up, down, into, onto, "off", out, to, from, across, through, upstairs, downstairs, over]
# Prepositions that give the object a destination ("put the mug on the shelf"): the object is
# moved to a place, so its own column does not make the command a hand-over.
destination_words: ["on", "in", onto, into, to, at, inside, under, beside, behind, by, near]
# The speaker's place as a goal: a pro-form of place ("bring it over here") or a path word
# whose object is the speaker ("over to me"): the thing ends with the user, a hand-over (pass),
# whatever the verb ("carry my tea over to me"). "For me" says whom the task serves, not where
# the thing goes ("carry these bags for me": move).
speaker_place_words: [here]
# Prepositions of a source: "the cardigan off the hook", "the tea from the kitchen" say where a
# thing is fetched from, not where it goes (a path word followed by "of" is one too: "out of").
source_words: [from, "off"]
# The preposition of "help me with X": the object X says the category.
with_words: [with]
# Modals and auxiliaries that make "I have" / "I get" a request ("may I have", "I'll have").
request_modals: [may, can, could, will, would, "'ll", "'d", shall, might]

# The object noun's column of Table 3.1 (eq. 3.1's nouns): WordNet synsets whose hyponyms
# collocate like that noun ("mug" like "cup", "breakfast" like "soup", "chair" like "sit").
# The nearest anchor above the noun's most frequent sense wins; the column's categories
# (the table's 1s in that column) are the categories the object allows.
noun_anchors:
  cup: [cup.n.01, drinking_vessel.n.01, tableware.n.01]
  beer: [beer.n.01, beverage.n.01, alcohol.n.01, helping.n.01]
  tool: [tool.n.01, implement.n.01]
  bed: [bed.n.01, furniture.n.01]
  fridge: [refrigerator.n.01, home_appliance.n.01]
  box: [box.n.01, container.n.01]
  soup: [soup.n.01, dish.n.02, nutriment.n.01, food.n.01]
  water: [water.n.06]
  apple: [apple.n.01, edible_fruit.n.01, produce.n.01, food.n.02]
  sit: [seat.n.03]
  stand: [floor.n.01, floor.n.04]
  walk: [stairs.n.01, stairway.n.01, step.n.04]

# Speech acts: a verb whose dominant senses all lie in these WordNet lexicographer files
# ("remind", "tell", "warn", "teach") and that governs an infinitive with the speaker as its
# object ("remind me to take my pills") asks the robot to say something; the speaker is to do
# the infinitive's task, so the command is none of the four tasks (unclassified).
speech_act_lexnames: [verb.communication, verb.cognition]

# A portion taken by mouth ("a spoonful", "another sip", "one more bite"): what is handed
# over so is fed, whatever the verb ("give me a spoonful of porridge": feed). WordNet synsets;
# a noun with a dominant sense at or below one of them is a portion.
feeding_portions: [spoon.n.02, mouthful.n.01, morsel.n.02, taste.n.05, swallow.n.01, swallow.n.02]
# The speaker's mouth as a destination ("hold the cup to my lips"): the object goes to be
# eaten or drunk, the feed task.
feeding_destinations: [mouth.n.01, mouth.n.02, lip.n.01]
# ... and the speaker as the inside a thing goes to ("ladle the broth into me"): only by mouth.
into_body_words: [into, inside]
# What can be passed, moved or fed is a physical thing: an object noun none of whose senses is
# in these lexicographer files ("give me a minute", "take care", "some advice": time, act,
# communication) names no object.
physical_noun_lexnames: [noun.artifact, noun.food, noun.object, noun.substance, noun.plant, noun.animal,
                         noun.body, noun.person, noun.possession]
# Columns of Table 3.1 whose nouns are places the user's body moves along ("the stairs", "the
# steps"): a self-motion verb may take one as its object ("climb the stairs"); a seat or a bed
# is moved when it is the object ("scoot the ottoman over").
traversed_columns: [walk]
# A verb the table and its WordNet mapping do not reach, whose dominant senses are all in these
# lexicographer files (physical actions: "snag", "toss", "hoist"), is read by its arguments:
# the speaker as recipient -> pass; an object sent to a place -> move; the speaker lifted or
# moved along a path -> support.
physical_verb_lexnames: [verb.contact, verb.motion, verb.possession]
# ... and a verb whose dominant senses are all in these (eating, drinking: "slurp", "munch")
# with a food object, or none, is the feed task.
consumption_verb_lexnames: [verb.consumption]

# Things operated where they are, not carried: a control of a machine ("the thermostat", "the
# doorbell", a switch) or a source of light ("the lights", "the lamp"). A command naming one
# without a verb ("The lights in the hall.", "The thermostat, it's freezing") asks to switch,
# set or ring it: none of the four tasks (the fragment stage leaves it unclassified).
operated_in_place: [control.n.09, source_of_illumination.n.01]
# Places the user's body goes to or rests on: furniture (a bed, a chair) or a room ("the
# toilet"). Named alone, without a verb or a path ("My bed, please, I'm tired"), the user asks
# to be taken there: support (a bed cannot be handed over).
body_destinations: [furniture.n.01, room.n.01]
