# Description of TALOS ($AFFORD_TEST_DATA/robots/talos_full_v2.urdf, tests/data/manifest.tsv) for afford's tests.
# The URDF has sole frames; the sole is taken as a 0.20 x 0.13 m rectangle centred on them.
robot: talos
end_effectors:
  left_hand: {kind: hand, link: gripper_left_base_link}
  right_hand: {kind: hand, link: gripper_right_base_link}
  left_foot:
    kind: foot
    link: left_sole_link
    contacts: [[0.10, 0.065, 0], [0.10, -0.065, 0], [-0.10, 0.065, 0], [-0.10, -0.065, 0]]
  right_foot:
    kind: foot
    link: right_sole_link
    contacts: [[0.10, 0.065, 0], [0.10, -0.065, 0], [-0.10, 0.065, 0], [-0.10, -0.065, 0]]
rest_posture: {leg_left_4_joint: 0.5, leg_right_4_joint: 0.5, leg_left_3_joint: -0.25, leg_right_3_joint: -0.25,
               leg_left_5_joint: -0.25, leg_right_5_joint: -0.25}
groups:
  left_arm: [arm_left_1_joint, arm_left_2_joint, arm_left_3_joint, arm_left_4_joint, arm_left_5_joint,
             arm_left_6_joint, arm_left_7_joint]
