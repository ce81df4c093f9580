# A small store whose items are called like the fulfillment domain's own names:
# `item` (a type), `on` (a predicate) and `movebase` (an action). Written for
# tests/e2e/test_reserved_ids.py; geometry as in domains/scenes/grocery.yaml.
# Format: domains/scenes/README.md.
name: reserved_ids
description: >
  counter_1 where the customer waits and display_1 (three-level shelf, front faces +x
  world). On display_1's middle level: `item` (a CoffeeCan, front row, centre) with `on`
  (a TeaBox) behind it, and `movebase` (a SnackCan, front row) beside it.

known_a_priori:
  furniture: [id, cls, pose, size, levels]
  items: [id, cls, shape, size, mass, believed_at]
  perceived: [item poses]

robot:
  model: mobile_panda
  id: robot_1
  base: {x: 1.5, y: 1.6, yaw: 1.5707963}      # at the counter, facing it

cameras:
  overview: {eye: [4.8, 3.8, 3.6], target: [1.2, -0.4, 0.5], fov: 60, width: 640, height: 480}

furniture:
  - {id: counter_1, cls: Counter, pose: {x: 1.5, y: 2.5, yaw: -1.5707963}, size: [0.6, 1.2, 0.75],
     levels: [0.75], colour: [0.55, 0.42, 0.3]}
  - {id: display_1, cls: Shelf, pose: {x: 0.0, y: 0.0, yaw: 0.0}, size: [0.4, 1.0, 1.55],
     levels: [0.45, 0.80, 1.15], board: 0.02, colour: [0.85, 0.8, 0.7]}

items:
  - {id: item, cls: CoffeeCan, shape: cylinder, size: [0.075, 0.075, 0.13], mass: 0.4,
     colour: [0.35, 0.2, 0.1], placement: {on: display_1, level: 1, offset: [0.09, 0.0]}}
  - {id: on, cls: TeaBox, shape: box, size: [0.12, 0.07, 0.07], mass: 0.1,
     colour: [0.2, 0.6, 0.3], placement: {on: display_1, level: 1, offset: [-0.09, 0.0]}}      # behind item
  - {id: movebase, cls: SnackCan, shape: cylinder, size: [0.07, 0.07, 0.10], mass: 0.15,
     colour: [0.9, 0.8, 0.1], placement: {on: display_1, level: 1, offset: [0.09, 0.18]}}
