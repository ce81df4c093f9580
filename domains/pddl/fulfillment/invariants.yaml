# What holds in every real state but the PDDL actions do not enforce (they are relaxed:
# FindObj adds (located ?i ?p) without deleting the item's other places). A goal that breaks
# one is unsatisfiable: planners.goal_check.contradiction refuses it before any action.
single_valued:       # predicate -> how many leading arguments fix the others
  "on": 1            # an item stands on one place at a time
  robot_at: 1        # the base stands at one target at a time
  holding: 0         # a single hand: one item held at a time
exclusive:           # atoms with the same first argument that cannot hold together
  - ["holding", "on"]  # a held item stands on no furniture
