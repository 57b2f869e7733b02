# The table scene (Fig. 6): the robot at (0.55, 0) facing +x, its head turned right and down onto
# the table (neck yaw -0.25, pitch 0.68 rad: its head camera's pose from its kinematics at each
# cloud's stamp). Camera -> perception -> affordances (a coarse right-hand map, cached); the hypotheses
# (support on the table top, lean on the wall, grasp on the can, the mug and the bottle) are on
# afford/affordances/hypotheses:  build/bin/afford topic echo afford/affordances/hypotheses -n 1
scenario: table
description: camera -> perception -> affordances on the table scene (Fig. 6)
components:
  - name: map_right_hand
    executable: afford
    task: true
    args: [reachability, generate, --robot, "${scenario_dir}/../components/robot/models/armar4_like/armar4_like.yaml",
           --eef, right_hand, --coarse, -j, "2", -q, --resume,
           -o, "${cache_dir}/armar4_like-right_hand-coarse.afrm"]
  # The right hand's extended manipulability map (ref. 19), fused with its stability map into M*S
  # (Eq. 3): Sec. 3.3's poses come from it.
  - name: map_right_hand_m
    executable: afford
    task: true
    after: [map_right_hand]
    args: [reachability, generate, --robot, "${scenario_dir}/../components/robot/models/armar4_like/armar4_like.yaml",
           --eef, right_hand, --kind, manipulability, --coarse, -j, "2", -q, --resume,
           -o, "${cache_dir}/armar4_like-right_hand-coarse-manipulability.afrm"]
  - name: fuse_right_hand
    executable: afford
    task: true
    after: [map_right_hand, map_right_hand_m]
    args: [reachability, fuse, --op, product, "${cache_dir}/armar4_like-right_hand-coarse.afrm",
           "${cache_dir}/armar4_like-right_hand-coarse-manipulability.afrm",
           -o, "${cache_dir}/armar4_like-right_hand-coarse-fused.afrm"]
  - name: robot
    executable: afford-sim-robot
    params: {stance: [0.55, 0, 0], posture: [neck_yaw=-0.25, neck_pitch=0.68]}
  - name: camera
    executable: afford-sim-camera
    params: {scene: "${scenario_dir}/../components/sim/scenes/table.yaml", mount: head_camera, rate_hz: 1}
  - name: perception
    executable: afford-perception
  - name: affordances
    executable: afford-affordances
    after: [fuse_right_hand]
    params:
      maps: ["${cache_dir}/armar4_like-right_hand-coarse.afrm", "${cache_dir}/armar4_like-right_hand-coarse-fused.afrm"]
  # The live 3D view: open http://127.0.0.1:8765/ (docs/viewer.md; Foxglove connects to
  # ws://127.0.0.1:8765). With that port taken (another scenario's viewer) it takes a free one and
  # logs it: <run folder>/viewer.log says "serving http://...".
  - name: viewer
    executable: afford-viewer
    # the maps the page may show on demand (its panel's "Reachability maps")
    params:
      port_if_busy: any
      maps: ["${cache_dir}/armar4_like-right_hand-coarse.afrm",
             "${cache_dir}/armar4_like-right_hand-coarse-fused.afrm"]
    required: false
