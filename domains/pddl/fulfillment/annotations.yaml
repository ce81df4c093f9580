# Sentences for the user interface and speech, one per PDDL action ({param} = the
# value of PDDL parameter ?param). The executive Action keeps the action's name as
# written here and all PDDL parameters in order (the TMI library, tmi/actions.yaml,
# reads them positionally). Optional per action: `action` (another executive name),
# `args` (a subset/reordering of the parameters).
MoveBase:
  say: "I am moving from {from} to {to}"
FindObj:
  say: "I am looking for {i} on {p}"
PickObject:
  say: "I am picking up {i} from {p}"
ReleaseObject:
  say: "I am putting {i} on {p}"
ReleaseAside:
  say: "I am moving {o} aside on {p} because it is in the way of {i}"
  args: [r, o, p, i, next]  # the base target ?t stays symbolic (the TMI releases from where the base is)
Dock:
  say: "I am docking at {d} to recharge"
