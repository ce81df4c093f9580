# Two item classes only: a shape classifier trained on this scene knows CoffeeCan and
# CerealBox and nothing else (tests/perception_classify/test_train_cli.py trains a small
# one on it and shows the grocery store, with ten more classes, refused by name).
# Format: domains/scenes/README.md.
name: two_classes
description: >
  counter_1 where the customer waits and display_1 holding a coffee can and a cereal box.

robot:
  model: mobile_panda
  id: robot_1
  base: {x: 1.5, y: 1.6, yaw: 1.5707963}

furniture:
  - {id: counter_1, cls: Counter, roles: [home], pose: {x: 1.5, y: 2.5, yaw: -1.5707963}, size: [0.6, 1.2, 0.75],
     levels: [0.75], colour: [0.55, 0.42, 0.3]}
  - {id: display_1, cls: Shelf, roles: [display], pose: {x: 0.0, y: 0.0, yaw: 0.0}, size: [0.4, 1.0, 1.55],
     levels: [0.45, 0.80, 1.15], board: 0.02, colour: [0.85, 0.8, 0.7]}

items:
  - {id: coffee_can_1, cls: CoffeeCan, shape: cylinder, size: [0.075, 0.075, 0.13], mass: 0.4,
     colour: [0.35, 0.2, 0.1], placement: {on: display_1, level: 1, offset: [0.09, 0.0]}}
  - {id: cereal_box_1, cls: CerealBox, shape: box, size: [0.16, 0.065, 0.24], mass: 0.35,
     colour: [0.95, 0.85, 0.3], placement: {on: display_1, level: 2, offset: [0.09, -0.36]}}
