# Description of Unitree G1 29-DoF ($AFFORD_TEST_DATA/robots/g1_29dof_rev_1_0.urdf, tests/data/manifest.tsv) for afford's
# tests. The sole contacts are the URDF's own foot collision spheres (z = -0.03, radius 5 mm).
robot: g1_29dof_rev_1_0
end_effectors:
  left_hand: {kind: hand, link: left_rubber_hand}
  right_hand: {kind: hand, link: right_rubber_hand}
  left_foot:
    kind: foot
    link: left_ankle_roll_link
    tcp: {xyz: [0, 0, -0.035]}
    contacts: [[-0.05, 0.025, 0], [-0.05, -0.025, 0], [0.12, 0.03, 0], [0.12, -0.03, 0]]
  right_foot:
    kind: foot
    link: right_ankle_roll_link
    tcp: {xyz: [0, 0, -0.035]}
    contacts: [[-0.05, 0.025, 0], [-0.05, -0.025, 0], [0.12, 0.03, 0], [0.12, -0.03, 0]]
rest_posture: {left_knee_joint: 0.3, right_knee_joint: 0.3}
groups:
  left_leg: [left_hip_pitch_joint, left_hip_roll_joint, left_hip_yaw_joint, left_knee_joint,
             left_ankle_pitch_joint, left_ankle_roll_joint]
