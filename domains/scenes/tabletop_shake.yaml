# The bag-shaking task of seed 001 on the tabletop platform: the fixed Panda on its post at
# the origin facing +x, table_1 in front of it (top 0.72 m, world x 0.30 .. 0.80) with
# nothing on it, so the cubes shaken out of the container land on a clear collection area.
# The container (an open thin-walled box with a handle) and its five cubes are built by
# skills.envs.shake from skills.ShakeParams, not by this file (a scene item is a box or a
# cylinder); the table is where they land and where perception counts them.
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
  - {id: table_1, cls: Table, pose: {x: 0.55, y: 0.0, yaw: 3.1415927}, size: [0.5, 0.9, 0.72],
     levels: [0.72], board: 0.03, colour: [0.7, 0.55, 0.4]}

items: []
