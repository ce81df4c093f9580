# Table 3.1 of the Test Action Bank thesis (section 3.2.2): each verb's
# collocation feature vector over the 12 nouns of eq. 3.1 (1 = the verb collocates with
# the noun: "move the bed", "pass me a cup"). The classifier compares a command's verb
# vector with the vectors of the four category keywords by cosine similarity (eq. 3.2).
nouns: [cup, beer, tool, bed, fridge, box, soup, water, apple, stand, sit, walk]

# category -> its keyword verb (section 3.2.2: "pass", "move", "feed" and "support"
# as each task category's keyword)
categories:
  pass: pass
  move: move
  feed: feed
  support: support

# the printed Table 3.1, row by row
table_3_1:
  pass:    [1, 1, 1, 0, 0, 1, 1, 1, 1, 0, 0, 0]
  give:    [1, 1, 1, 0, 0, 1, 1, 1, 1, 0, 0, 0]
  bring:   [1, 1, 1, 0, 0, 1, 1, 1, 1, 0, 0, 0]
  move:    [0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0]
  take:    [0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0]
  carry:   [0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0]
  feed:    [0, 1, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0]
  need:    [0, 1, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0]
  drink:   [0, 1, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0]
  support: [0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1]
  stand:   [0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1]
  sit:     [0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1]

# Verbs the text of 3.2.2 lists among "the chosen verbs" but the printed table omits:
# "walk" (13th in the list; the thesis's "help me walk to the upstairs" has similarity 1
# with "support by arm", Figure 5.17), so its row is the support row.
listed_in_text:
  walk:    [0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1]

# The WordNet 3.0 sense(s) each verb has in the thesis's commands ("pass me a cup": pass.v.05,
# "place into the hands of"; "move this bed": move.v.02, "cause to move", not travel.v.01).
# A verb missing from the table is mapped to the verb whose sense its own senses reach
# (synonyms: the same synset; then hypernyms), so "hand" -> pass (pass.v.05) but "step",
# whose hypernym travel.v.01 merely has the lemma "move", reaches no sense of the table.
wordnet_senses:
  pass: [pass.v.05]
  give: [give.v.03]
  bring: [bring.v.01, bring.v.04]
  move: [move.v.02]
  take: [take.v.04]
  carry: [transport.v.02]
  feed: [feed.v.01, feed.v.02, feed.v.06]
  need: [want.v.02, need.v.03]
  drink: [drink.v.01]
  support: [hold.v.10]
  stand: [stand.v.01, stand.v.10]
  sit: [sit.v.01, sit_down.v.01]
  walk: [walk.v.01]
