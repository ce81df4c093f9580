# Stacking demonstration 2, before: a can and a box apart on the table (knowplan learn, seed 003).
name: stack_demo_2_before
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
- id: box_1
  cls: CerealBox
  shape: box
  size: [0.168, 0.138, 0.062]
  mass: 0.5
  colour: [0.8, 0.6, 0.3, 1.0]
  placement:
    'on': table_1
    offset: [0.029, 0.17]
    yaw: 0.17
- id: can_1
  cls: SodaCan
  shape: cylinder
  size: [0.064, 0.064, 0.12]
  mass: 0.3
  colour: [0.7, 0.1, 0.1, 1.0]
  placement:
    'on': table_1
    offset: [0.008, -0.143]
