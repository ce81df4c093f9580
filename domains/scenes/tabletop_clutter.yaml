# The paper's second platform (Figure 12b): a fixed-base arm at a post next to a table,
# a target in the back occluded by the items in front, a basket for removed objects.
# Format: domains/scenes/README.md. table_1 has yaw pi: its front (+x local) faces the
# robot (-x world), so positive offsets x are near the robot.
name: tabletop_clutter
description: >
  Fixed Panda on a post at the origin facing +x; table_1 in front of it (top 0.72 m,
  spanning world x 0.30 .. 0.80); eight items in three rows; the target coffee_can_1
  stands in the back row (world x 0.70) behind cereal_box_1 (turned to show its broad
  side) and juice_bottle_1; basket_1 (floor 0.45 m) stands to the robot's right.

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
  - {id: basket_1, cls: Basket, pose: {x: 0.1, y: -0.5, yaw: 1.5707963}, size: [0.3, 0.4, 0.6],
     levels: [0.45], board: 0.015, colour: [0.3, 0.3, 0.6]}

items:
  - {id: coffee_can_1, cls: CoffeeCan, shape: cylinder, size: [0.075, 0.075, 0.13], mass: 0.4,
     colour: [0.35, 0.2, 0.1], placement: {on: table_1, level: 0, offset: [-0.15, 0.0]}}     # target, back row
  - {id: cereal_box_1, cls: CerealBox, shape: box, size: [0.16, 0.065, 0.24], mass: 0.35,
     colour: [0.95, 0.85, 0.3], placement: {on: table_1, level: 0, offset: [0.0, 0.0], yaw: 1.5707963}}
  - {id: juice_bottle_1, cls: JuiceBottle, shape: cylinder, size: [0.065, 0.065, 0.22], mass: 0.5,
     colour: [1.0, 0.6, 0.1], placement: {on: table_1, level: 0, offset: [0.0, 0.13]}}
  - {id: snack_can_1, cls: SnackCan, shape: cylinder, size: [0.07, 0.07, 0.10], mass: 0.15,
     colour: [0.9, 0.8, 0.1], placement: {on: table_1, level: 0, offset: [0.0, -0.14]}}
  - {id: milk_carton_1, cls: MilkCarton, shape: box, size: [0.07, 0.07, 0.2], mass: 1.0,
     colour: [0.95, 0.95, 0.95], placement: {on: table_1, level: 0, offset: [-0.15, 0.16]}}
  - {id: water_bottle_1, cls: WaterBottle, shape: cylinder, size: [0.065, 0.065, 0.21], mass: 0.5,
     colour: [0.5, 0.8, 1.0], placement: {on: table_1, level: 0, offset: [-0.15, -0.16]}}
  - {id: soda_can_1, cls: SodaCan, shape: cylinder, size: [0.066, 0.066, 0.12], mass: 0.35,
     colour: [0.7, 0.0, 0.0], placement: {on: table_1, level: 0, offset: [0.14, -0.1]}}
  - {id: tea_box_1, cls: TeaBox, shape: box, size: [0.12, 0.07, 0.07], mass: 0.1,
     colour: [0.2, 0.6, 0.3], placement: {on: table_1, level: 0, offset: [0.14, 0.1]}}
