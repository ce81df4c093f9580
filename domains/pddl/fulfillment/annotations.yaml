# How each PDDL action becomes an executive Action (planners.actions.Action):
#   action: the name the executive sees, args: which PDDL parameters it gets (in order),
#   say: the sentence for the user interface and speech ({param} = PDDL parameter name).
MoveBase:
  action: MoveBase
  args: [r, from, to]
  say: "I am moving from {from} to {to}"
FindObj:
  action: FindObj
  args: [i, p]
  say: "I am looking for {i} on {p}"
PickObject:
  action: PickObject
  args: [i, p]
  say: "I am picking up {i} from {p}"
ReleaseObject:
  action: ReleaseObject
  args: [i, p]
  say: "I am putting {i} on {p}"
ReleaseAside:
  action: ReleaseObject
  args: [o, p]
  say: "I am moving {o} aside on {p} because it is in the way of {i}"
