# A store nobody tuned for: no shipped id, a declared item class, two displays,
# roles from the scene and the ontology (the single Counter is the home).
name: renamed_store
description: >
  till_1 (the only Counter: the home), aisle_a and aisle_b (displays), back_room (the
  storage). yogurt_1 is of a class the scene declares (Yogurt under Food); the KB believes
  it on aisle_a, but it stands on back_room. mug_1 has no belief and stands in plain view
  on aisle_b. ghost_can_1 is believed on aisle_a and is nowhere.
classes:
  Yogurt: {parent: Food}

robot:
  model: mobile_panda
  id: robot_1
  base: {x: 1.5, y: 1.6, yaw: 1.5707963}

furniture:
  - {id: till_1, cls: Counter, pose: {x: 1.5, y: 2.5, yaw: -1.5707963}, size: [0.6, 1.2, 0.75], levels: [0.75]}
  - {id: aisle_a, cls: Shelf, roles: [display], pose: {x: 0.0, y: 0.0, yaw: 0.0}, size: [0.4, 1.0, 1.25],
     levels: [0.5, 0.85]}
  - {id: aisle_b, cls: Shelf, roles: [display], pose: {x: 0.0, y: -2.5, yaw: 0.0}, size: [0.4, 1.0, 1.25],
     levels: [0.5, 0.85]}
  - {id: back_room, cls: Storage, pose: {x: 3.0, y: -2.5, yaw: 3.1415927}, size: [0.4, 1.0, 1.25],
     levels: [0.5, 0.85]}

items:
  - {id: yogurt_1, cls: Yogurt, shape: cylinder, size: [0.07, 0.07, 0.1], mass: 0.15,
     placement: {on: back_room, level: 1, offset: [0.09, 0.0]}, believed_at: aisle_a}
  - {id: mug_1, cls: Mug, shape: cylinder, size: [0.075, 0.075, 0.1], mass: 0.3,
     placement: {on: aisle_b, level: 1, offset: [0.09, 0.2]}, believed_at: null}
  - {id: ghost_can_1, cls: SoupCan, shape: cylinder, size: [0.07, 0.07, 0.1], mass: 0.35,
     pose: {x: 6.0, y: 6.0, z: 0.05}, believed_at: aisle_a}
  - {id: tea_box_1, cls: TeaBox, shape: box, size: [0.12, 0.07, 0.07], mass: 0.1,
     placement: {on: aisle_a, level: 1, offset: [0.09, -0.2]}}
