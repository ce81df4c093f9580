# A table the robot never saw: a peg rail and a tag with a loop (knowplan do hang ...);
# evaluation.demos.hang_scene(0). Compound items: boxes [centre, size] about the item's centre.
name: hang_new_table
robot:
  model: fixed_panda
  id: robot_1
  base: {x: 0.0, y: 0.0, yaw: 0.0}
cameras:
  cam_0:
    eye: [1.45, 0.0, 1.32]
    target: [0.55, 0.0, 0.77]
    fov: 50
    width: 320
    height: 240
  cam_1:
    eye: [0.55, 0.9, 1.32]
    target: [0.55, 0.0, 0.77]
    fov: 50
    width: 320
    height: 240
  cam_2:
    eye: [0.55, -0.9, 1.32]
    target: [0.55, 0.0, 0.77]
    fov: 50
    width: 320
    height: 240
  cam_3:
    eye: [1.2, 0.65, 1.32]
    target: [0.55, 0.0, 0.77]
    fov: 50
    width: 320
    height: 240
  cam_robot_side:
    eye: [-0.2, 0.0, 1.27]
    target: [0.55, 0.0, 0.72]
    fov: 50
    width: 320
    height: 240
  cam_rail:
    eye: [0.05, -0.162, 1.17]
    target: [0.635, -0.162, 1.02]
    fov: 50
    width: 320
    height: 240
furniture:
- id: table_1
  cls: Table
  pose: {x: 0.55, y: 0.0, yaw: 3.141592653589793}
  size: [0.5, 0.9, 0.72]
  levels: [0.72]
  board: 0.03
- id: basket_1
  cls: Basket
  roles: [home]
  pose: {x: 0.08, y: -0.47, yaw: 1.5707963267948966}
  size: [0.3, 0.44, 0.55]
  levels: [0.5]
  board: 0.015
items:
- id: rail_1
  cls: PegRail
  shape: compound
  size: [0.19, 0.3, 0.4]
  boxes:
  - - [-0.015, 0.0, -0.1925]
    - [0.16, 0.3, 0.015]
  - - [-0.015, 0.0, 0.0075]
    - [0.02, 0.3, 0.385]
  - - [0.045, -0.1, 0.16]
    - [0.1, 0.012, 0.012]
  - - [0.091, -0.1, 0.172]
    - [0.008, 0.012, 0.014]
  - - [0.045, 0.0, 0.16]
    - [0.1, 0.012, 0.012]
  - - [0.091, 0.0, 0.172]
    - [0.008, 0.012, 0.014]
  - - [0.045, 0.1, 0.16]
    - [0.1, 0.012, 0.012]
  - - [0.091, 0.1, 0.172]
    - [0.008, 0.012, 0.014]
  mass: 4.0
  colour: [0.5, 0.35, 0.2, 1.0]
  placement:
    'on': table_1
    offset: [-0.0853, 0.1616]
    yaw: 0.201
- id: tag_1
  cls: LoopTag
  shape: compound
  size: [0.06494, 0.04, 0.28605]
  boxes:
  - - [0.0, 0.0, -0.03276]
    - [0.05186, 0.04, 0.22053]
  - - [0.0, 0.0, 0.13802]
    - [0.06494, 0.02, 0.01]
  - - [-0.02747, 0.0, 0.11026]
    - [0.01, 0.02, 0.06552]
  - - [0.02747, 0.0, 0.11026]
    - [0.01, 0.02, 0.06552]
  mass: 0.2
  colour: [0.3, 0.5, 0.8, 1.0]
  placement:
    'on': table_1
    offset: [0.0605, -0.156]
    yaw: -1.4369
classes:
  PegRail: {parent: Box}
  LoopTag: {parent: Box}
