# A staircase with handrails (Fig. 8 of Kaiser et al., IJHR 2015). World frame: x up the stairs,
# y left, z up, metres. Four steps of 0.17 m rise and 0.28 m going (within building codes:
# rise 0.15-0.19 m, going >= 0.26 m), 1.0 m wide, ending in a landing before a wall.
# Handrails: radius 0.02 m (a 40 mm grip, inside the 32-50 mm of building codes), their axes 0.9 m
# above the nosing line; the left one on the side wall (45 mm clearance), the right one on two posts.
name: staircase
description: four steps with a landing, a side wall with a handrail, a handrail on posts, a back wall
objects:
  - {name: floor, shape: box, size: [6.0, 5.0, 0.05], position: [1.0, 0.0, -0.025]}
  - {name: step_1, shape: box, size: [2.0, 1.0, 0.17], position: [2.0, 0.0, 0.085]}
  - {name: step_2, shape: box, size: [1.72, 1.0, 0.34], position: [2.14, 0.0, 0.17]}
  - {name: step_3, shape: box, size: [1.44, 1.0, 0.51], position: [2.28, 0.0, 0.255]}
  - {name: landing, shape: box, size: [1.16, 1.0, 0.68], position: [2.42, 0.0, 0.34]}
  - {name: side_wall, shape: box, size: [3.6, 0.1, 2.6], position: [1.2, 0.6, 1.3]}
  - {name: back_wall, shape: box, size: [0.1, 2.4, 2.6], position: [3.05, -0.1, 1.3]}
  # Axis through (1.4, y, 1.313) at the stair pitch atan(0.17/0.28) = 31.26 deg: pitch 90 - 31.26.
  - {name: handrail_left, shape: cylinder, radius: 0.02, length: 1.4, position: [1.4, 0.485, 1.313],
     rpy_deg: [0, 58.74, 0]}
  - {name: handrail_right, shape: cylinder, radius: 0.02, length: 1.4, position: [1.4, -0.45, 1.313],
     rpy_deg: [0, 58.74, 0]}
  - {name: post_front, shape: cylinder, radius: 0.025, length: 0.98, position: [0.85, -0.45, 0.49]}
  - {name: post_top, shape: cylinder, radius: 0.025, length: 0.985, position: [1.98, -0.45, 1.1725]}
cameras:
  # Head-camera-like views, 1-3 m from the first step.
  - {name: front_1m, position: [0.0, -0.05, 1.55], look_at: [1.3, 0.0, 0.6]}
  - {name: front_2m, position: [-0.9, -0.1, 1.6], look_at: [1.4, 0.0, 0.6]}
  - {name: oblique_3m, position: [-1.1, -1.2, 1.65], look_at: [1.5, 0.1, 0.7]}
  # The robot's head camera when it stands at (0.55, -0.05), facing +x (afford-affordances' default X_SC).
  - {name: robot_head, position: [0.6, -0.05, 1.55], look_at: [1.55, -0.05, 0.9]}
  # The same robot before the first step, next to the right handrail: standing at (0.65, -0.25), the
  # head tilted down onto the first tread (Fig. 10).
  - {name: robot_head_step, position: [0.7, -0.25, 1.55], look_at: [1.4, -0.25, 0.5]}
