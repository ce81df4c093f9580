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
#     heaped_over (item)            tell heaped_over(item, B) where the item was seen resting above
#                                   basket B's rim (B stays full when its pose is forgotten next)
# lifecycle: what retracts each told fact (planners/reactions/lifecycle.py). After every
#   action, before its reaction tells anything new, the events it brought end older facts:
#   moves_item: kind -> outcomes (success, a cause, or default: any failure) after which the
#               action's item stands elsewhere than before: the robot moved it
#   moved_m:    a newer perception this far (metres) from the pose believed when the fact was
#               told: the item is somewhere else (closer is perception noise)
#   facts: told fact ->
#     args:            a role name for each argument (in order), used below
#     retracted_by:    event -> the arguments it watches:
#                        moved      the robot moved that item (moves_item)
#                        displaced  a perception newer than the fact puts it elsewhere (moved_m)
#                                   than believed (or last seen) at the tell; the robot: its base
#                        seen       any perception of it newer than the fact
#     kept_while_held: arguments whose own `moved` does not end the fact while their item is
#                      in the hand (a held item's perceptions never end a fact)
#   A fact not listed lasts until a step retracts it (released, uncovered) or the goal ends.
#   unmovable(X, R) is told by the Task Manager, not a step: an action on an item the goal does
#   not name (moved only because it is in the way of or may hide the goal's item) exhausted
#   its tries (planners/reactions/attempts.py); the plans skip X until this retracts it.
actions:
  MoveBase:      {kind: move, params: {robot: r, target: to}}
  FindObj:       {kind: find, params: {robot: r, item: i, place: p}}
  PickObject:    {kind: pick, params: {robot: r, item: i, place: p}}
  ReleaseObject: {kind: release, params: {robot: r, item: i, place: p}}
  ReleaseAside:  {kind: relocate, params: {robot: r, item: o, place: p, beneficiary: i}}
  Dock:          {kind: dock, params: {robot: r, place: d}}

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
    # the TMI looked where it stood after the slip: the KB knows. A slip is chance, so the
    # attempt log never ends it: an item moved only to look behind it that slipped counts as
    # one of the removals (moved_for_hidden), or slipping hiders spend the replan budget
    GRASP_LOST: [moved_for_hidden, forget_base_near]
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
    # still in the hand after a failed set-aside: it has left the spot it hid all the same (uncovered)
    BLOCKED_BY: {tell: [moved_for_beneficiary, occludes], when_held: [moved_for_beneficiary, uncovered, no_release]}
    OUT_OF_REACH: {tell: [moved_for_beneficiary, detour_unreachable, unreachable_from, forget_base_near],
                   when_held: [moved_for_beneficiary, uncovered, detour_unreachable, no_release, forget_base_near]}
    GRASP_LOST: [moved_for_beneficiary, forget_pose, forget_base_near]
    # let go, though not where it was meant to go: it has left the spot it hid, look there again
    RELEASE_FAILED: {tell: [moved_for_beneficiary, uncovered, forget_pose], when_held: [moved_for_beneficiary, uncovered, no_release]}
    default: {tell: [moved_for_beneficiary], when_held: [moved_for_beneficiary, uncovered, no_release]}
  dock:         # a failed docking is tried again from a new plan (MoveBase to the dock first)
    default: [forget_base_near]

lifecycle:
  moved_m: 0.03
  moves_item:
    pick: [success, GRASP_LOST]         # taken off its furniture, or knocked while slipping
    release: [success, default]         # set down, or let go somewhere (a held one stays kept)
    relocate: [success, default]        # moved aside, or fell over on the way
  facts:
    occludes:          # told from BLOCKED_BY: O is in the way of T
      args: [occluder, target]
      retracted_by: {moved: [occluder, target], displaced: [occluder, target]}
      kept_while_held: [occluder]       # being carried aside: still what the plan clears away
    unreachable_from:  # the arm did not reach I from the front of F
      args: [item, place]
      retracted_by: {moved: [item], displaced: [item]}
    not_found:         # I was looked for at F and not seen
      args: [item, place]
      retracted_by: {seen: [item]}
    base_blocked:      # the base cannot get to T (an item's pose is the target)
      args: [robot, target]
      retracted_by: {moved: [target], displaced: [target]}
    unmovable:         # R tried to move X out of the way (a hider, an occluder) and could not
      args: [item, robot]
      retracted_by: {moved: [item], displaced: [item, robot]}  # seen elsewhere; the base elsewhere
