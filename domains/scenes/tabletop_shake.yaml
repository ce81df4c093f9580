# The bag-shaking task of seed 001 on the tabletop platform: the fixed Panda on its post at
# the origin facing +x, table_1 in front of it (top 0.72 m, world x 0.30 .. 0.80) with
# only bag_1 on it, so the cubes shaken out of the container land on a clear collection area.
# A scene item is a box or a cylinder: bag_1 stands here as a box of the container's size;
# with a learned policy beside this file (tabletop_shake.shake.policy.json, written by
# `knowplan learn-skill shake tabletop_shake`) the Engine builds the real container in its
# place (an open thin-walled box with a handle holding five cubes, skills.runner) and the
# tabletop domain's ShakeOut shakes them out; the table is where perception counts them.
name: tabletop_shake
description: >
  Fixed Panda on a post at the origin facing +x; table_1 in front of it (top 0.72 m,
  spanning world x 0.30 .. 0.80, y -0.45 .. 0.45), clear: the collection area of the
  bag-shaking skill.

robot:
  model: fixed_panda
  id: robot_1
  base: {x: 0.0, y: 0.0, yaw: 0.0}

cameras:
  overview: {eye: [1.6, -1.2, 1.6], target: [0.5, 0.0, 0.85], fov: 60, width: 640, height: 480}

furniture:
  - {id: table_1, cls: Table, roles: [home], pose: {x: 0.55, y: 0.0, yaw: 3.1415927}, size: [0.5, 0.9, 0.72],
     levels: [0.72], board: 0.03, colour: [0.7, 0.55, 0.4]}

classes:
  Bag: {parent: Item}

items:
  - {id: bag_1, cls: Bag, shape: box, size: [0.11, 0.07, 0.105], mass: 0.4, believed_at: table_1,
     colour: [0.2, 0.5, 0.8], placement: {on: table_1, level: 0, offset: [0.15, -0.22]}}
