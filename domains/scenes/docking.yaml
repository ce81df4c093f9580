# A charging room (seed 001: vision-based docking and recharging): a docking station on the
# west wall with its ArUco marker and charging contacts, a counter far from it (the home the
# robot serves), and free floor within 3 m of the dock for docking trials from any entry angle.
# Format: domains/scenes/README.md. Furniture front = local +x face.
name: docking
description: >
  dock_1 stands at the west wall facing +x world, its charging contacts at the height of the
  robot's chassis on its centre line and ArUco marker 7 (4x4_50, 0.24 m) at 0.8 m, offset 0.2 m
  to its right as seen from in front (in front of the robot's side-mounted camera once it is
  docked, clear of its folded arm). counter_1 (the home) stands 4 m east.

robot:
  model: mobile_panda
  id: robot_1
  base: {x: 2.0, y: 0.0, yaw: 3.1415927}
  battery: {capacity_wh: 100, recharge_below_wh: 30, drain_wh_per_m: 0.8, drain_wh_per_arm_s: 0.05,
            idle_wh_per_s: 0.005, charge_wh_per_s: 1.0}

cameras:
  overview: {eye: [2.5, -3.5, 3.0], target: [0.5, 0.0, 0.5], fov: 60, width: 640, height: 480}

furniture:
  - {id: dock_1, cls: Dock, pose: {x: -0.1, y: 0.0, yaw: 0.0}, size: [0.2, 0.8, 1.2], levels: [1.2],
     colour: [0.3, 0.35, 0.45], marker: {id: 7, size: 0.24, height: 0.8, offset: 0.2, dictionary: 4x4_50}}
  - {id: counter_1, cls: Counter, roles: [home], pose: {x: 4.5, y: 0.0, yaw: 3.1415927}, size: [0.6, 1.2, 0.75],
     levels: [0.75], colour: [0.55, 0.42, 0.3]}

items: []
