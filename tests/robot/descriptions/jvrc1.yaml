# Description of JVRC-1 ($AFFORD_TEST_DATA/robots/jvrc1.urdf, tests/data/manifest.tsv) for afford's tests.
# Sole geometry is estimated (no meshes): the sole plane 0.1 m below the ankle frame, a 0.22 x 0.12 m
# rectangle a little ahead of the ankle. The hand TCPs are the wrist frames, axes not remapped.
robot: jvrc1
end_effectors:
  left_hand: {kind: hand, link: l_wrist}
  right_hand: {kind: hand, link: r_wrist}
  left_foot:
    kind: foot
    link: l_ankle
    tcp: {xyz: [0, 0, -0.1]}
    contacts: [[0.13, 0.06, 0], [0.13, -0.06, 0], [-0.09, 0.06, 0], [-0.09, -0.06, 0]]
  right_foot:
    kind: foot
    link: r_ankle
    tcp: {xyz: [0, 0, -0.1]}
    contacts: [[0.13, 0.06, 0], [0.13, -0.06, 0], [-0.09, 0.06, 0], [-0.09, -0.06, 0]]
rest_posture: {R_KNEE: 0.4, L_KNEE: 0.4, R_HIP_P: -0.2, L_HIP_P: -0.2, R_ANKLE_P: -0.2, L_ANKLE_P: -0.2}
groups:
  right_arm: [R_SHOULDER_P, R_SHOULDER_R, R_SHOULDER_Y, R_ELBOW_P, R_ELBOW_Y, R_WRIST_R, R_WRIST_Y]
  left_leg: [L_HIP_P, L_HIP_R, L_HIP_Y, L_KNEE, L_ANKLE_R, L_ANKLE_P]
