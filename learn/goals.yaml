# How a learned task's rules become a goal of this robot's PDDL domain (tabletop).
# A task whose rules include every rule of an entry is achieved by that entry's goal:
#   rules  rows [role, feature, relation, role, feature] the task must contain
#   goal   the PDDL goal, {object_0} / {object_1} replaced by the grounded item ids
#   fits   [role, feature, role, feature]: the first feature's footprint must fit within
#          the second's (a top wider than the bottom's surface is refused at grounding)
goals:
  - rules: [[object_1, base, touching, object_0, surface]]
    goal: "(on_item {object_1} {object_0})"
    fits: [object_1, base, object_0, surface]
  - rules: [[object_0, peg, inside, object_1, hole]]
    goal: "(hung_on {object_1} {object_0})"
