# Robot description of the bundled humanoid (components/robot/include/afford/robot/description.hpp).
robot: armar4_like
urdf: armar4_like.urdf
end_effectors:
  left_hand:
    kind: hand
    link: l_tcp          # palm centre, Fig. 7 axes (see generate.py)
    # palm corners (the hand box is 0.18 m along the fingers, x, by 0.09 m across, y): a lean or
    # support keeps them on the surface
    contacts: [[0.09, 0.045, 0], [0.09, -0.045, 0], [-0.09, 0.045, 0], [-0.09, -0.045, 0]]
  right_hand:
    kind: hand
    link: r_tcp
    contacts: [[0.09, 0.045, 0], [0.09, -0.045, 0], [-0.09, 0.045, 0], [-0.09, -0.045, 0]]
  left_foot:
    kind: foot
    link: l_sole         # sole centre below the ankle: z up, x forward
    # sole corners (the foot box is 0.24 x 0.11 m, 2 cm ahead of the ankle)
    contacts: [[0.14, 0.055, 0], [0.14, -0.055, 0], [-0.10, 0.055, 0], [-0.10, -0.055, 0]]
  right_foot:
    kind: foot
    link: r_sole
    contacts: [[0.14, 0.055, 0], [0.14, -0.055, 0], [-0.10, 0.055, 0], [-0.10, -0.055, 0]]
# A relaxed stance: knees slightly bent, elbows bent, arms slightly away from the body.
rest_posture:
  l_hip_pitch: -0.25
  l_knee: 0.5
  l_ankle_pitch: -0.25
  r_hip_pitch: -0.25
  r_knee: 0.5
  r_ankle_pitch: -0.25
  # Arms 20 deg out from the body: the IK's objective pulls free joints to this posture, and with
  # 0.15 rad a free arm hung against a bent thigh (43 of 44 IK failures in ik_bench were that).
  l_shoulder_roll: 0.35
  r_shoulder_roll: -0.35
  l_elbow: -0.5
  r_elbow: -0.5
groups:
  left_leg: [l_hip_yaw, l_hip_roll, l_hip_pitch, l_knee, l_ankle_pitch, l_ankle_roll]
  right_leg: [r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee, r_ankle_pitch, r_ankle_roll]
  torso: [torso_yaw, torso_pitch, torso_roll]
  left_arm: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow, l_wrist_yaw, l_wrist_pitch, l_wrist_roll]
  right_arm: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow, r_wrist_yaw, r_wrist_pitch, r_wrist_roll]
  head: [neck_yaw, neck_pitch]
self_collision:
  # Links that touch by design (besides parent-child pairs, which are never checked).
  allowed_pairs: [[pelvis, l_thigh], [pelvis, r_thigh], [chest, l_upper_arm], [chest, r_upper_arm]]
