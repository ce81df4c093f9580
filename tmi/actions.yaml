# The TMI action library (paper III.B.4 (A), Figure 8a): each symbolic action of the
# task plan is split into atomic steps; each step names the primitive the executor runs.
#
# handler: "module:Class" of the TMI handler that performs the action (a subclass of
#          tmi.actions.base.ActionHandler); your own package may provide one, so a new
#          action needs a PDDL operator, an entry here and a handler, no knowplan edit.
# params:  the action's PDDL parameters, in order (domains/pddl/*/domain.pddl); a list
#          of lists gives alternative signatures, chosen by the number of arguments.
#          Names the executor looks for: robot, item, place (where an item is picked
#          from or released to), from, to; others are carried along unused.
# yaw_variation: whether the handler varies the approach yaw (+-8 degree steps) when
#          planning fails (paper III.B.4 (D)); false: only the initial approach is tried.
# steps:   run in order. Fields:
#   name       what the step is called in Outcome.motions
#   primitive  executor primitive: base_plan, base_approach, point_camera, perceive,
#              arm_plan, gripper_close, gripper_open, check_grasp, check_release
#   goal       the pose the step moves to (computed by tmi.poses / tmi.grasps):
#              ready, pregrasp, grasp, lift, postgrasp, prerelease, release, retreat,
#              base_goal, viewpoint, thread (HangOn: along the peg)
#              (every arm_plan step of a try is planned before anything moves;
#              execution follows once all of the try's motions are found)
#   held       true when the hand carries the item (the collision checker includes it)
#   near       true for the short cautious motion into clutter (contacts with the
#              target are allowed at the goal)

PickObject:
  handler: tmi.actions.pick:PickObject
  params: [robot, item, place]
  yaw_variation: true
  steps:
    - {name: reach_pregrasp, primitive: arm_plan, goal: pregrasp}
    - {name: approach_grasp, primitive: arm_plan, goal: grasp, near: true}
    - {name: close_gripper, primitive: gripper_close}
    - {name: check_grasp, primitive: check_grasp}
    - {name: lift, primitive: arm_plan, goal: lift, held: true, near: true}
    - {name: postgrasp, primitive: arm_plan, goal: postgrasp, held: true}
    - {name: return_ready, primitive: arm_plan, goal: ready, held: true}

ReleaseObject: &release
  handler: tmi.actions.release:ReleaseObject
  params: [robot, item, place]
  yaw_variation: true
  steps:
    - {name: reach_prerelease, primitive: arm_plan, goal: prerelease, held: true}
    - {name: approach_release, primitive: arm_plan, goal: release, held: true, near: true}
    - {name: open_gripper, primitive: gripper_open}
    - {name: retreat, primitive: arm_plan, goal: retreat, near: true}
    - {name: return_ready, primitive: arm_plan, goal: ready}
    - {name: check_release, primitive: check_release}

MoveBase:
  handler: tmi.actions.move_base:MoveBase
  params: [robot, from, to]
  yaw_variation: false
  steps:
    - {name: global_navigation, primitive: base_plan, goal: base_goal}
    - {name: local_approach, primitive: base_approach, goal: base_goal}

FindObj:
  handler: tmi.actions.find_obj:FindObj
  params: [robot, item, place]
  yaw_variation: false
  steps:
    - {name: point_camera, primitive: point_camera, goal: viewpoint}
    - {name: perceive, primitive: perceive}

# Relocate an occluder out of the way of another item (paper IV.D.1): the same steps as
# ReleaseObject. Fulfillment releases it back on the furniture it came from; the
# tabletop domain drops it into the destination (the basket).
ReleaseAside:
  <<: *release
  params:
    - [robot, item, place, beneficiary, next]
    - [robot, item, from, place, beneficiary, next]

# Shake a container's contents out with a learned skill (seed 001, skills/): the handler
# asks the skill runner (tmi.interfaces.SkillRunner, wired by knowplan) to grasp and lift
# the container, run the learned policy and count what came out by looking.
ShakeOut:
  handler: tmi.actions.shake_out:ShakeOut
  params: [robot, item, place]
  yaw_variation: false
  steps:
    - {name: grasp_and_lift, primitive: skill}
    - {name: shake, primitive: skill}
    - {name: verify_empty, primitive: perceive}

# Dock at a charging station (seed 001): servo the base from the camera's view of the dock's
# ArUco marker to its charging contacts, then charge (tmi/actions/dock.py).
Dock:
  handler: tmi.actions.dock:Dock
  params: [robot, place]
  yaw_variation: false
  steps:
    - {name: servo_to_contacts, primitive: dock_servo}
    - {name: charge, primitive: charge}

# Put the held item on top of another item (learned tasks, learn/): ReleaseObject's steps,
# the release pose over the support item's top (tmi/actions/place_on.py).
PlaceOn:
  <<: *release
  handler: tmi.actions.place_on:PlaceOn
  params: [robot, item, onto, place]

# Hang the held item by its aperture on a peg of another item (learned tasks, learn/): in
# front of the peg's tip with the aperture centred on it, along the peg in a straight
# line, down until the aperture's top is just above the peg, open, back out along the peg
# (tmi/actions/hang_on.py).
HangOn:
  handler: tmi.actions.hang_on:HangOn
  params: [robot, item, onto, place]
  yaw_variation: true
  steps:
    - {name: reach_prehang, primitive: arm_plan, goal: prerelease, held: true}
    - {name: thread, primitive: arm_plan, goal: thread, held: true, near: true}
    - {name: approach_release, primitive: arm_plan, goal: release, held: true, near: true}
    - {name: open_gripper, primitive: gripper_open}
    - {name: retreat, primitive: arm_plan, goal: retreat, near: true}
    - {name: return_ready, primitive: arm_plan, goal: ready}
    - {name: check_release, primitive: check_release}
