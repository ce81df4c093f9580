# The paper's second platform (Figure 12b): a fixed-base arm at a post next to a table,
# a target in the back occluded by the items in front, a basket for removed objects.
# Format: domains/scenes/README.md. table_1 has yaw pi: its front (+x local) faces the
# robot (-x world), so positive offsets x are near the robot (world x = 0.55 - offset x,
# world y = -offset y).
name: tabletop_clutter
description: >
  Fixed Panda on a post at the origin facing +x, its camera on a bracket 0.30 m above the
  table; table_1 in front of it (top 0.72 m, spanning world x 0.30 .. 0.80); eight items in
  three rows; the target coffee_can_1 stands in the back row (world x 0.70) right behind
  the tall cereal_box_1 (turned to show its narrow side, so a side grasp fits it), which
  hides it from the camera; basket_1 (a low tray: floor 0.50 m, rim 0.55 m) stands to the
  robot's right, within reach.

known_a_priori:
  furniture: [id, cls, pose, size, levels]
  items: [id, cls, shape, size, mass, believed_at]
  perceived: [item poses]

robot:
  model: fixed_panda
  id: robot_1
  base: {x: 0.0, y: 0.0, yaw: 0.0}

cameras:
  overview: {eye: [1.9, 1.3, 1.8], target: [0.45, -0.1, 0.7], fov: 60, width: 640, height: 480}
  front: {eye: [-0.6, 0.0, 1.4], target: [0.55, 0.0, 0.75], fov: 60, width: 640, height: 480}

furniture:
  - {id: table_1, cls: Table, pose: {x: 0.55, y: 0.0, yaw: 3.1415927}, size: [0.5, 0.9, 0.72],
     levels: [0.72], board: 0.03, colour: [0.7, 0.55, 0.4]}
  - {id: basket_1, cls: Basket, roles: [home], pose: {x: 0.08, y: -0.47, yaw: 1.5707963}, size: [0.3, 0.44, 0.55],
     levels: [0.50], board: 0.015, colour: [0.3, 0.3, 0.6]}

items:
  # back row (offset x -0.16): nothing behind it, so it hides nothing
  - {id: coffee_can_1, cls: CoffeeCan, shape: cylinder, size: [0.075, 0.075, 0.13], mass: 0.4,
     colour: [0.35, 0.2, 0.1], placement: {on: table_1, level: 0, offset: [-0.16, 0.0]}}     # target
  - {id: milk_carton_1, cls: MilkCarton, shape: box, size: [0.07, 0.07, 0.2], mass: 1.0,
     colour: [0.95, 0.95, 0.95], placement: {on: table_1, level: 0, offset: [-0.16, 0.13]}}
  - {id: water_bottle_1, cls: WaterBottle, shape: cylinder, size: [0.065, 0.065, 0.21], mass: 0.5,
     colour: [0.5, 0.8, 1.0], placement: {on: table_1, level: 0, offset: [-0.16, -0.13]}}
  - {id: juice_bottle_1, cls: JuiceBottle, shape: cylinder, size: [0.065, 0.065, 0.22], mass: 0.5,
     colour: [1.0, 0.6, 0.1], placement: {on: table_1, level: 0, offset: [-0.16, 0.27]}}
  - {id: soda_can_1, cls: SodaCan, shape: cylinder, size: [0.066, 0.066, 0.12], mass: 0.35,
     colour: [0.7, 0.0, 0.0], placement: {on: table_1, level: 0, offset: [-0.16, -0.27]}}
  # middle row: the tall box right in front of the target (its 0.16 m along the table depth)
  - {id: cereal_box_1, cls: CerealBox, shape: box, size: [0.16, 0.065, 0.24], mass: 0.35,
     colour: [0.95, 0.85, 0.3], placement: {on: table_1, level: 0, offset: [0.0, 0.0]}}
  # front row: low items (under half the target's height they hide nothing), clear of the
  # corridor to the middle of the table
  - {id: tea_box_1, cls: TeaBox, shape: box, size: [0.12, 0.07, 0.05], mass: 0.1,
     colour: [0.2, 0.6, 0.3], placement: {on: table_1, level: 0, offset: [0.15, 0.17]}}
  - {id: snack_can_1, cls: SnackCan, shape: cylinder, size: [0.07, 0.07, 0.06], mass: 0.15,
     colour: [0.9, 0.8, 0.1], placement: {on: table_1, level: 0, offset: [0.15, -0.17]}}
