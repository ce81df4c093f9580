# See ../fulfillment/annotations.yaml for the format.
FindObj:
  say: "I am looking for {i} on {p}"
PickObject:
  say: "I am picking up {i} from {p}"
ReleaseObject:
  say: "I am putting {i} on {p}"
ReleaseAside:
  say: "I am putting {o} into {dest} because it is in the way of {i}"
ShakeOut:
  say: "I am shaking the contents out of {c} over {p}"
PlaceOn:
  say: "I am putting {i} on top of {b}"
HangOn:
  say: "I am hanging {i} on {b}"
