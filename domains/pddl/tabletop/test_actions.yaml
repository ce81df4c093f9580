# How this robot performs the Test Action Bank's test actions (knowplan.commands; the bank
# and its test actions: tab/). Each test action the bank can retrieve maps to a PDDL goal over
# {item} (the candidate), {robot}, {home} (where the user is served, the furniture with the
# role `home`) and {origin} (where the candidate was taken from).
#   phase: probe    shown to the user before they answer (take the candidate up, hold it
#                   toward them);
#   phase: deliver  done once the user accepted the candidate.
# A retrieved test action not listed here has no counterpart on this robot (walking with the
# user, supporting an arm): the command reports that it cannot be performed and does not act.
test_actions:
  take up:   {phase: probe, goal: "(holding {item})"}
  take back: {phase: probe, goal: "(and (holding {item}) (robot_at {robot} {home}))"}
  put down:  {phase: deliver, goal: "(on {item} {home})"}
  release:   {phase: deliver, goal: "(on {item} {home})"}
# A candidate the user rejected goes back where it came from.
on_reject: "(on {item} {origin})"
# At most this many candidates are shown before the robot gives up asking.
max_candidates: 3
