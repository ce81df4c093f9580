# See ../fulfillment/recovery.yaml for the format. No base motion here (fixed-base arm).
actions:
  FindObj:       {kind: find, params: {robot: r, item: i, place: p}}
  PickObject:    {kind: pick, params: {robot: r, item: i, place: p}}
  ReleaseObject: {kind: release, params: {robot: r, item: i, place: p}}
  # place is the table the object came from (where the beneficiary was not found)
  ReleaseAside:  {kind: relocate, params: {robot: r, item: o, place: p, beneficiary: i}}
  # learned tasks: the item ?i put on (or hung on) the item ?b that stands on ?p
  PlaceOn:       {kind: place_on, params: {robot: r, item: i, place: p, onto: b}}
  HangOn:        {kind: place_on, params: {robot: r, item: i, place: p, onto: b}}

reactions:
  find:
    NOT_FOUND: [not_found]
    BLOCKED_BY: [occludes]
    OUT_OF_REACH: [detour_unreachable, unreachable_from, forget_base_near]
    GRASP_LOST: [forget_pose, forget_base_near]
    RELEASE_FAILED: [forget_pose]
  pick:
    NO_GRASP: [moved_for_hidden, forget_pose, forget_base_near]
    BLOCKED_BY: [occludes]
    OUT_OF_REACH: [detour_unreachable, unreachable_from, forget_base_near]
    GRASP_LOST: [forget_base_near]  # the TMI looked where it stood after the slip: the KB knows
    default: [forget_pose, forget_base_near]
  release:
    success: [released]
    BLOCKED_BY: {tell: [occludes], when_held: [no_release]}
    OUT_OF_REACH: {tell: [detour_unreachable, unreachable_from, forget_base_near],
                   when_held: [detour_unreachable, no_release, forget_base_near]}
    GRASP_LOST: [forget_pose, forget_base_near]
    RELEASE_FAILED: {tell: [forget_pose], when_held: [no_release]}
    default: {tell: [], when_held: [no_release]}
  relocate:
    success: [released, uncovered]
    # still in the hand after a failed set-aside: it has left the spot it hid all the same (uncovered)
    BLOCKED_BY: {tell: [moved_for_beneficiary, occludes], when_held: [moved_for_beneficiary, uncovered, no_release]}
    OUT_OF_REACH: {tell: [moved_for_beneficiary, detour_unreachable, unreachable_from, forget_base_near],
                   when_held: [moved_for_beneficiary, uncovered, detour_unreachable, no_release, forget_base_near]}
    GRASP_LOST: [moved_for_beneficiary, forget_pose, forget_base_near]
    # let go, though not where it was meant to go: it has left the spot it hid, look there again
    # dropped onto what lies in a basket (above its rim): the basket stays full when the pose is forgotten
    RELEASE_FAILED: {tell: [moved_for_beneficiary, uncovered, heaped_over, forget_pose],
                     when_held: [moved_for_beneficiary, uncovered, no_release]}
    default: {tell: [moved_for_beneficiary], when_held: [moved_for_beneficiary, uncovered, no_release]}
  place_on:
    success: [released]
    # not where it was let go (it fell off, or the other item is not where it was believed):
    # look for both again, then pick it up again
    RELEASE_FAILED: {tell: [forget_pose, forget_onto], when_held: [forget_onto]}
    NOT_FOUND: [forget_onto]
    GRASP_LOST: [forget_pose, forget_base_near]
    default: {tell: [forget_onto], when_held: [forget_onto]}

lifecycle:  # as ../fulfillment/recovery.yaml
  moved_m: 0.03
  moves_item:
    pick: [success, GRASP_LOST]
    release: [success, default]
    relocate: [success, default]
    place_on: [success, default]
  facts:
    occludes:
      args: [occluder, target]
      retracted_by: {moved: [occluder, target], displaced: [occluder, target]}
      kept_while_held: [occluder]
    unreachable_from:
      args: [item, place]
      retracted_by: {moved: [item], displaced: [item]}
    not_found:
      args: [item, place]
      retracted_by: {seen: [item]}
    unmovable:
      args: [item, robot]
      retracted_by: {moved: [item], displaced: [item, robot]}
    heaped_over:
      args: [item, basket]
      retracted_by: {moved: [item], seen: [item]}
