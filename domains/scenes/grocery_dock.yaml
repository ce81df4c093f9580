# The grocery store (grocery.yaml) with a battery on the robot and a docking station
# (seed 001: autonomous recharging): dock_1 stands by the wall east of the counter, its
# front (with the charging contacts and ArUco marker 7) facing -x world.
# Format: domains/scenes/README.md. Furniture front = local +x face.
name: grocery_dock
description: >
  grocery.yaml plus a docking station (dock_1) and a battery on the robot. Small retail store: counter_1 where the customer waits, display_1 (three-level shelf,
  front faces +x world) and storage_1 (three-level shelf, front faces -x world).
  Back-row items stand behind taller front-row items and are occluded when the
  head camera looks straight at them (snack_can_2 behind juice_bottle_1, soup_can_2 behind
  water_bottle_1, cookie_box_2 behind cookie_box_1, tea_box_1 behind coffee_can_1,
  cereal_box_2 behind cereal_box_1, soda_can_2 behind soda_can_1 in the storage).
  The lowest boards hold a front row only: reaching the back row there, the Panda's
  forearm meets the board above.
  coffee_can_1 is the only CoffeeCan on the display (front row, middle level, centre);
  coffee_can_2 is in the storage. SodaCan and MilkCarton are stocked in the storage
  only (replenishment). Free display slots (furniture frame offsets, front row x = 0.09):
  level 0 y = -0.18, 0.0, 0.18 and 0.36; level 1 y = 0.36; level 2 y = 0.18
  (and every back-row slot not listed below).

known_a_priori:
  furniture: [id, cls, pose, size, levels]
  items: [id, cls, shape, size, mass, believed_at]
  perceived: [item poses]

robot:
  model: mobile_panda
  id: robot_1
  base: {x: 1.5, y: 1.6, yaw: 1.5707963}      # at the counter, facing it
  # Wh and Wh per metre / arm second / idle second; an order from the display to the counter
  # takes about 2.5 Wh, so a full battery serves about ten before the recharge rule (below 12 Wh)
  # sends the robot to the dock
  battery: {capacity_wh: 40, recharge_below_wh: 12, drain_wh_per_m: 0.8, drain_wh_per_arm_s: 0.05,
            idle_wh_per_s: 0.005, charge_wh_per_s: 1.0}

cameras:
  overview: {eye: [4.8, 3.8, 3.6], target: [1.2, -0.4, 0.5], fov: 60, width: 640, height: 480}
  display: {eye: [1.7, 0.0, 1.3], target: [0.0, 0.0, 0.8], fov: 60, width: 640, height: 480}
  storage: {eye: [1.3, -2.5, 1.3], target: [3.0, -2.5, 0.8], fov: 60, width: 640, height: 480}

furniture:
  - {id: counter_1, cls: Counter, roles: [home], pose: {x: 1.5, y: 2.5, yaw: -1.5707963}, size: [0.6, 1.2, 0.75],
     levels: [0.75], colour: [0.55, 0.42, 0.3]}
  - {id: display_1, cls: Shelf, roles: [display], pose: {x: 0.0, y: 0.0, yaw: 0.0}, size: [0.4, 1.0, 1.55],
     levels: [0.45, 0.80, 1.15], board: 0.02, colour: [0.85, 0.8, 0.7]}
  - {id: storage_1, cls: Shelf, roles: [storage], pose: {x: 3.0, y: -2.5, yaw: 3.1415927}, size: [0.4, 1.0, 1.55],
     levels: [0.45, 0.80, 1.15], board: 0.02, colour: [0.6, 0.65, 0.7]}
  - {id: dock_1, cls: Dock, pose: {x: 3.3, y: 1.2, yaw: 3.1415927}, size: [0.2, 0.8, 1.2], levels: [1.2],
     colour: [0.3, 0.35, 0.45], marker: {id: 7, size: 0.24, height: 0.8, offset: 0.2, dictionary: 4x4_50}}

items:
  # ---- display_1, level 0 (z 0.45): a front row only (the back row is out of the arm's reach)
  - {id: soup_can_1, cls: SoupCan, shape: cylinder, size: [0.07, 0.07, 0.10], mass: 0.35,
     colour: [0.8, 0.1, 0.1], placement: {on: display_1, level: 0, offset: [0.09, -0.36]}}
  # ---- display_1, level 1 (z 0.80)
  - {id: cookie_box_1, cls: CookieBox, shape: box, size: [0.12, 0.06, 0.18], mass: 0.2,
     colour: [0.6, 0.35, 0.15], placement: {on: display_1, level: 1, offset: [0.09, -0.36]}}
  - {id: cookie_box_2, cls: CookieBox, shape: box, size: [0.12, 0.06, 0.18], mass: 0.2,
     colour: [0.6, 0.35, 0.15], placement: {on: display_1, level: 1, offset: [-0.09, -0.36]}} # behind cookie_box_1
  - {id: coffee_can_1, cls: CoffeeCan, shape: cylinder, size: [0.075, 0.075, 0.13], mass: 0.4,
     colour: [0.35, 0.2, 0.1], placement: {on: display_1, level: 1, offset: [0.09, 0.0]}}
  - {id: tea_box_1, cls: TeaBox, shape: box, size: [0.12, 0.07, 0.07], mass: 0.1,
     colour: [0.2, 0.6, 0.3], placement: {on: display_1, level: 1, offset: [-0.09, 0.0]}}      # behind coffee_can_1
  - {id: snack_can_1, cls: SnackCan, shape: cylinder, size: [0.07, 0.07, 0.10], mass: 0.15,
     colour: [0.9, 0.8, 0.1], placement: {on: display_1, level: 1, offset: [0.09, 0.18]}}
  - {id: juice_bottle_1, cls: JuiceBottle, shape: cylinder, size: [0.065, 0.065, 0.22], mass: 0.5,
     colour: [1.0, 0.6, 0.1], placement: {on: display_1, level: 1, offset: [0.09, -0.18]}}
  - {id: snack_can_2, cls: SnackCan, shape: cylinder, size: [0.07, 0.07, 0.10], mass: 0.15,
     colour: [0.9, 0.8, 0.1], placement: {on: display_1, level: 1, offset: [-0.09, -0.18]}}   # behind juice_bottle_1
  # ---- display_1, level 2 (z 1.15)
  - {id: cereal_box_1, cls: CerealBox, shape: box, size: [0.16, 0.065, 0.24], mass: 0.35,
     colour: [0.95, 0.85, 0.3], placement: {on: display_1, level: 2, offset: [0.09, -0.36]}}
  - {id: cereal_box_2, cls: CerealBox, shape: box, size: [0.16, 0.065, 0.24], mass: 0.35,
     colour: [0.95, 0.85, 0.3], placement: {on: display_1, level: 2, offset: [-0.09, -0.36]}} # behind cereal_box_1
  - {id: chips_tube_1, cls: ChipsTube, shape: cylinder, size: [0.075, 0.075, 0.23], mass: 0.2,
     colour: [0.1, 0.5, 0.2], placement: {on: display_1, level: 2, offset: [0.09, 0.0]}}
  - {id: mug_1, cls: Mug, shape: cylinder, size: [0.08, 0.08, 0.095], mass: 0.3,
     colour: [0.9, 0.9, 0.95], placement: {on: display_1, level: 2, offset: [0.09, 0.36]}}
  - {id: water_bottle_1, cls: WaterBottle, shape: cylinder, size: [0.065, 0.065, 0.21], mass: 0.5,
     colour: [0.5, 0.8, 1.0], placement: {on: display_1, level: 2, offset: [0.09, -0.18]}}
  - {id: soup_can_2, cls: SoupCan, shape: cylinder, size: [0.07, 0.07, 0.10], mass: 0.35,
     colour: [0.8, 0.1, 0.1], placement: {on: display_1, level: 2, offset: [-0.09, -0.18]}}   # behind water_bottle_1
  # ---- storage_1 (front faces -x world)
  - {id: soda_can_1, cls: SodaCan, shape: cylinder, size: [0.066, 0.066, 0.12], mass: 0.35,
     colour: [0.7, 0.0, 0.0], placement: {on: storage_1, level: 1, offset: [0.09, -0.18]}}
  - {id: soda_can_2, cls: SodaCan, shape: cylinder, size: [0.066, 0.066, 0.12], mass: 0.35,
     colour: [0.7, 0.0, 0.0], placement: {on: storage_1, level: 1, offset: [-0.09, -0.18]}}   # behind soda_can_1
  # (the soda cans stand on level 1: a back-row item on level 0 is out of the arm's reach,
  #  its forearm meets the board above)
  - {id: milk_carton_1, cls: MilkCarton, shape: box, size: [0.07, 0.07, 0.2], mass: 1.0,
     colour: [0.95, 0.95, 0.95], placement: {on: storage_1, level: 0, offset: [0.09, 0.18]}}
  - {id: water_bottle_2, cls: WaterBottle, shape: cylinder, size: [0.065, 0.065, 0.21], mass: 0.5,
     colour: [0.5, 0.8, 1.0], placement: {on: storage_1, level: 0, offset: [0.09, 0.36]}}
  - {id: coffee_can_2, cls: CoffeeCan, shape: cylinder, size: [0.075, 0.075, 0.13], mass: 0.4,
     colour: [0.35, 0.2, 0.1], placement: {on: storage_1, level: 1, offset: [0.09, 0.0]}}
  - {id: cookie_box_3, cls: CookieBox, shape: box, size: [0.12, 0.06, 0.18], mass: 0.2,
     colour: [0.6, 0.35, 0.15], placement: {on: storage_1, level: 1, offset: [0.09, 0.36]}}
  - {id: cereal_box_3, cls: CerealBox, shape: box, size: [0.16, 0.065, 0.24], mass: 0.35,
     colour: [0.95, 0.85, 0.3], placement: {on: storage_1, level: 2, offset: [0.09, 0.0]}}
  - {id: tea_box_2, cls: TeaBox, shape: box, size: [0.12, 0.07, 0.07], mass: 0.1,
     colour: [0.2, 0.6, 0.3], placement: {on: storage_1, level: 2, offset: [0.09, -0.36]}}
