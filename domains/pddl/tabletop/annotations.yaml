# See ../fulfillment/annotations.yaml for the format.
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
  args: [o, dest]
  say: "I am putting {o} into {dest} because it is in the way of {i}"
