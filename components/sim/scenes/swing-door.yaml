# A swing door of two wings in a wall (Fig. 12 of Kaiser et al., IJHR 2015): the left wing is locked,
# the right one swings freely and stands ajar by 12 degrees. World frame: x through the door, y left,
# z up, metres. Opening 1.2 m x 2.05 m, wings 40 mm thick.
name: swing-door
description: a wall with a double swing door; left wing locked, right wing free and ajar
objects:
  - {name: floor, shape: box, size: [8.0, 6.0, 0.05], position: [1.5, 0.0, -0.025]}
  - {name: wall_left, shape: box, size: [0.12, 1.6, 2.6], position: [1.5, 1.45, 1.3]}
  - {name: wall_right, shape: box, size: [0.12, 1.6, 2.6], position: [1.5, -1.45, 1.3]}
  - {name: wall_above, shape: box, size: [0.12, 1.3, 0.5], position: [1.5, 0.0, 2.35]}
  - {name: door_left, shape: box, size: [0.04, 0.6, 2.03], position: [1.5, 0.3, 1.025],
     physics: {kind: fixed, mass_kg: 25}}
  # Hinged at its outer edge (y = -0.6 in W, y = -0.3 in the wing's frame), turned 12 deg away from the
  # viewer about that edge: the centre moves from (1.5, -0.3) to (1.5 + 0.3 sin 12, -0.6 + 0.3 cos 12).
  - {name: door_right, shape: box, size: [0.04, 0.6, 2.03], position: [1.5624, -0.3066, 1.025],
     rpy_deg: [0, 0, -12],
     physics: {kind: hinge, stiffness: 0.5, max_travel: 1.57, mass_kg: 25, hinge_point: [0, -0.3, 0],
               hinge_axis: [0, 0, 1]}}
  - {name: room_wall, shape: box, size: [0.1, 6.0, 2.6], position: [4.2, 0.0, 1.3]}
cameras:
  - {name: front_1m, position: [0.35, 0.0, 1.5], look_at: [1.5, 0.0, 1.1]}
  - {name: front_2m, position: [-0.4, 0.1, 1.55], look_at: [1.5, 0.0, 1.0]}
  - {name: oblique_3m, position: [-0.8, 1.2, 1.6], look_at: [1.5, 0.0, 1.0]}
  # The robot's head camera when it stands at (0.9, 0), facing the door (afford-affordances' default X_SC).
  - {name: robot_head, position: [0.95, 0.0, 1.55], look_at: [1.9, 0.0, 0.9]}
