# A small store where the ordered item is delivered and the restock that follows fails,
# deterministically: the stock records say the storage holds a soda can (soda_can_1
# believed at storage_1), but it is not there (it stands outside the store), so the
# robot looks for it, does not find it anywhere it may be, gives up and returns home.
# Used by tests/e2e/test_outcomes.py, which also relies on the scene declaring no
# cameras (a --snapshots run fails after its first action). Format: domains/scenes/README.md.
name: restock_fails
description: >
  counter_1 where the customer waits, display_1 holding only coffee_can_1 (the item the
  test orders), storage_1 believed to hold soda_can_1 (the display has no SodaCan, so the
  idle robot restocks it), though soda_can_1 truly stands far outside the store.

robot:
  model: mobile_panda
  id: robot_1
  base: {x: 1.5, y: 1.6, yaw: 1.5707963}      # at the counter, facing it

furniture:
  - {id: counter_1, cls: Counter, pose: {x: 1.5, y: 2.5, yaw: -1.5707963}, size: [0.6, 1.2, 0.75],
     levels: [0.75], colour: [0.55, 0.42, 0.3]}
  - {id: display_1, cls: Shelf, roles: [display], pose: {x: 0.0, y: 0.0, yaw: 0.0}, size: [0.4, 1.0, 1.55],
     levels: [0.45, 0.80, 1.15], board: 0.02, colour: [0.85, 0.8, 0.7]}
  - {id: storage_1, cls: Shelf, roles: [storage], pose: {x: 3.0, y: -2.5, yaw: 3.1415927}, size: [0.4, 1.0, 1.55],
     levels: [0.45, 0.80, 1.15], board: 0.02, colour: [0.6, 0.65, 0.7]}

items:
  - {id: coffee_can_1, cls: CoffeeCan, shape: cylinder, size: [0.075, 0.075, 0.13], mass: 0.4,
     colour: [0.35, 0.2, 0.1], placement: {on: display_1, level: 1, offset: [0.09, 0.0]}}
  # not where the stock records say: far outside the store, seen from nowhere the robot goes
  - {id: soda_can_1, cls: SodaCan, shape: cylinder, size: [0.066, 0.066, 0.12], mass: 0.35,
     colour: [0.7, 0.0, 0.0], pose: {x: 6.0, y: 6.0, z: 0.06, yaw: 0.0}, believed_at: storage_1}
