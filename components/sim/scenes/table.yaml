# A table with objects, a chair next to it and a wall behind (Fig. 6 of Kaiser et al., IJHR 2015).
# World frame: x away from the viewer, y left, z up, metres. Table top at 0.76 m (a desk: 0.72-0.76 m),
# seat at 0.47 m. Objects: a drink can (r 33 mm), a mug (r 40 mm), a bottle (r 35 mm), a box.
name: table
description: a table with a can, a mug, a bottle and a box, a chair beside it, a wall behind
objects:
  - {name: floor, shape: box, size: [6.0, 6.0, 0.05], position: [1.0, 0.0, -0.025]}
  - {name: wall, shape: box, size: [0.1, 4.0, 2.5], position: [2.3, 0.0, 1.25]}
  - {name: table_top, shape: box, size: [0.8, 1.2, 0.04], position: [1.4, 0.0, 0.74]}
  - {name: table_leg_1, shape: box, size: [0.05, 0.05, 0.72], position: [1.05, 0.55, 0.36]}
  - {name: table_leg_2, shape: box, size: [0.05, 0.05, 0.72], position: [1.05, -0.55, 0.36]}
  - {name: table_leg_3, shape: box, size: [0.05, 0.05, 0.72], position: [1.75, 0.55, 0.36]}
  - {name: table_leg_4, shape: box, size: [0.05, 0.05, 0.72], position: [1.75, -0.55, 0.36]}
  - {name: can, shape: cylinder, radius: 0.033, length: 0.12, position: [1.2, 0.25, 0.82]}
  - {name: mug, shape: cylinder, radius: 0.04, length: 0.1, position: [1.35, -0.1, 0.81]}
  - {name: bottle, shape: cylinder, radius: 0.035, length: 0.25, position: [1.55, 0.1, 0.885]}
  - {name: cereal_box, shape: box, size: [0.08, 0.2, 0.28], position: [1.5, -0.35, 0.9], rpy_deg: [0, 0, 15],
     physics: {kind: movable, stiffness: 0, mass_kg: 0.4}}
  - {name: chair_seat, shape: box, size: [0.45, 0.45, 0.04], position: [1.35, -0.95, 0.45],
     physics: {kind: movable, stiffness: 2000, max_travel: 0.05, mass_kg: 6}}
  - {name: chair_back, shape: box, size: [0.45, 0.04, 0.45], position: [1.35, -1.155, 0.695]}
  - {name: chair_leg_1, shape: box, size: [0.03, 0.03, 0.43], position: [1.15, -0.75, 0.215]}
  - {name: chair_leg_2, shape: box, size: [0.03, 0.03, 0.43], position: [1.55, -0.75, 0.215]}
  - {name: chair_leg_3, shape: box, size: [0.03, 0.03, 0.43], position: [1.15, -1.15, 0.215]}
  - {name: chair_leg_4, shape: box, size: [0.03, 0.03, 0.43], position: [1.55, -1.15, 0.215]}
cameras:
  - {name: front_1m, position: [0.3, -0.1, 1.45], look_at: [1.35, -0.2, 0.7]}
  - {name: front_2m, position: [-0.5, -0.3, 1.6], look_at: [1.3, -0.3, 0.65]}
  - {name: oblique_3m, position: [-0.9, 1.0, 1.65], look_at: [1.3, -0.3, 0.6]}
  # The robot's head camera when it stands at (0.55, 0), facing +x, the head turned to the right.
  - {name: robot_head, position: [0.6, 0.0, 1.55], look_at: [1.5, -0.4, 0.75]}
