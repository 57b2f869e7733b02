# The staircase demo (Fig. 8-10 of Kaiser et al., IJHR 2015): the robot stands before the first
# step next to the right handrail, at (0.65, -0.25) facing +x, its head camera tilted down onto the
# first tread. Simulated camera -> perception -> affordances (stability and manipulability maps of
# the right hand and foot, made once at a coarse resolution and cached, fused into M*S) -> the planner asks
# the whole-body IK for Fig. 10's configurations (grasp the handrail; grasp it and put the right
# foot on the first step), prints them and writes <run folder>/planner-result.json.
#   build/bin/afford scenario start scenarios/staircase.yaml      # ends when the planner is done
scenario: staircase
description: camera -> perception -> affordances -> whole-body IK on the staircase (Fig. 10)
dds: {transport: "shm,udp"}   # domain: AFFORD_DOMAIN, else 0
components:
  # Coarse stability maps (10 cm cells, 3x3 directions per cube face, 6 twists; 1.5 M samples):
  # --resume leaves a finished map as it is, so they are made once.
  - name: map_right_hand
    executable: afford
    task: true
    args: [reachability, generate, --robot, "${scenario_dir}/../components/robot/models/armar4_like/armar4_like.yaml",
           --eef, right_hand, --coarse, -j, "2", -q, --resume,
           -o, "${cache_dir}/armar4_like-right_hand-coarse.afrm"]
  - name: map_right_foot
    executable: afford
    task: true
    after: [map_right_hand]   # one at a time: each uses both cores
    args: [reachability, generate, --robot, "${scenario_dir}/../components/robot/models/armar4_like/armar4_like.yaml",
           --eef, right_foot, --coarse, -j, "2", -q, --resume,
           -o, "${cache_dir}/armar4_like-right_foot-coarse.afrm"]
  # Extended manipulability maps (ref. 19) of the same grid, fused with the stability maps into
  # M*S (Eq. 3): the poses of Sec. 3.3 come from the fused maps, Eq. 5 from the stability maps.
  - name: map_right_hand_m
    executable: afford
    task: true
    after: [map_right_foot]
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
  - name: map_right_foot_m
    executable: afford
    task: true
    after: [map_right_hand_m]
    args: [reachability, generate, --robot, "${scenario_dir}/../components/robot/models/armar4_like/armar4_like.yaml",
           --eef, right_foot, --kind, manipulability, --coarse, -j, "2", -q, --resume,
           -o, "${cache_dir}/armar4_like-right_foot-coarse-manipulability.afrm"]
  - name: fuse_right_foot
    executable: afford
    task: true
    after: [map_right_foot, map_right_foot_m]
    args: [reachability, fuse, --op, product, "${cache_dir}/armar4_like-right_foot-coarse.afrm",
           "${cache_dir}/armar4_like-right_foot-coarse-manipulability.afrm",
           -o, "${cache_dir}/armar4_like-right_foot-coarse-fused.afrm"]
  - name: camera
    executable: afford-sim-camera
    params: {scene: "${scenario_dir}/../components/sim/scenes/staircase.yaml", camera: robot_head_step, rate_hz: 1}
  - name: perception
    executable: afford-perception
  - name: affordances
    executable: afford-affordances
    after: [fuse_right_hand, fuse_right_foot]
    params:
      maps: ["${cache_dir}/armar4_like-right_hand-coarse.afrm", "${cache_dir}/armar4_like-right_foot-coarse.afrm",
             "${cache_dir}/armar4_like-right_hand-coarse-fused.afrm", "${cache_dir}/armar4_like-right_foot-coarse-fused.afrm"]
      # The head camera in the stance frame: (0.7, -0.25, 1.55) looking at (1.4, -0.25, 0.5) in the
      # world, the robot at (0.65, -0.25).
      camera_position_m: [0.05, 0.0, 1.55]
      camera_look_at_m: [0.75, 0.0, 0.5]
  - name: ik
    executable: afford-ik
  - name: planner
    executable: afford-planner
    after: [affordances, ik]
    restart: never
    ends_scenario: true
