# What the Task Manager does when an action of this domain succeeds or fails
# (planners/reactions/table.py loads and checks this file; planners/reactions/reactor.py carries it out).
#
# actions: PDDL action name -> its role:
#   kind:   move | find | pick | release | relocate (or a kind of your own with its
#           reactions below; `move` is the base motion: detours of blocked base targets
#           apply to it, and a domain without one is for a fixed-base arm)
#   params: role -> PDDL parameter name (without '?'): robot, item, place, target
#           (where a move goes), beneficiary (the item a relocation clears the way for).
#           The parameter must reach the executive (annotations.yaml `args`).
# reactions: kind -> when -> reaction; `when` is a failure cause (planners.actions.Cause,
#   e.g. OUT_OF_REACH), `default` (any cause not listed, or none) or `success`.
#   A reaction is a list of steps, or a mapping
#     tell:      the steps (KB facts told / retracted / forgotten), in order
#     when_held: the steps instead, when the action's item is still in the hand
#     replan:    true (default): replan the goal from the updated KB state;
#                false: the goal fails with the cause as the reason
#   A cause not listed and no `default`: nothing is told, the goal is replanned.
#   Steps (roles they need):
#     not_found (item, place)       tell not_found(item, place): look elsewhere
#     occludes (item)               tell occludes(x, item) for each object x of the failure
#     unreachable_from (item, place) tell unreachable_from(item, place): move closer
#     forget_pose (item)            forget the item's pose unless it is held (perceive again)
#     forget_base_near (robot)      the base is no longer close to an item (MoveBase again)
#     no_release (robot, place)     tell no_release(base target, place): set it down elsewhere
#     moved_for_hidden (item)       the item counts as moved for the not-found items it may hide
#     moved_for_beneficiary (item, beneficiary)  the item counts as moved for the beneficiary
#     base_blocked (robot, target)  retry once, then detour item <-> furniture front, then
#                                   tell base_blocked(robot, target)
#     detour_unreachable (robot)    the detoured base target does not reach either: blocked
#     base_near (robot, target)     keep base_near(robot, item) in step with the base
#     released (item)               retract occludes(item, _) and no_release(_, _): stale
#     uncovered (item, beneficiary, place)  retract not_found(beneficiary, place), tell moved_for
actions:
  MoveBase:      {kind: move, params: {robot: r, target: to}}
  FindObj:       {kind: find, params: {robot: r, item: i, place: p}}
  PickObject:    {kind: pick, params: {robot: r, item: i, place: p}}
  ReleaseObject: {kind: release, params: {robot: r, item: i, place: p}}
  ReleaseAside:  {kind: relocate, params: {robot: r, item: o, place: p, beneficiary: i}}

reactions:
  move:
    success: [base_near]
    BASE_BLOCKED: [base_blocked]
    OUT_OF_REACH: [detour_unreachable, forget_base_near]
    GRASP_LOST: [forget_base_near]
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
    default: [forget_pose, forget_base_near]  # MOTION_FAILED, NOT_FOUND, ...: Figure 17b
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
    BLOCKED_BY: {tell: [moved_for_beneficiary, occludes], when_held: [moved_for_beneficiary, no_release]}
    OUT_OF_REACH: {tell: [moved_for_beneficiary, detour_unreachable, unreachable_from, forget_base_near],
                   when_held: [moved_for_beneficiary, detour_unreachable, no_release, forget_base_near]}
    GRASP_LOST: [moved_for_beneficiary, forget_pose, forget_base_near]
    RELEASE_FAILED: {tell: [moved_for_beneficiary, forget_pose], when_held: [moved_for_beneficiary, no_release]}
    default: {tell: [moved_for_beneficiary], when_held: [moved_for_beneficiary, no_release]}
