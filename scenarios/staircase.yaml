# The staircase demo (Fig. 8-10 of Kaiser et al., IJHR 2015), the loop of Fig. 11: the robot
# stands before the first step next to the right handrail, at (0.65, -0.25) facing +x, bent
# forward at the hips (torso pitch 0.3 rad: with the neck at its 0.8 rad limit its head camera sees
# the first tread at its feet). It looks around (a head scan of 4 views; the camera's pose from its
# kinematics), afford-memory builds what it believes from every view (stability and manipulability
# maps of the right hand and foot, made once at a coarse resolution and cached, fused into M*S),
# afford-verify presses on the handrail it would hold (the hold of the right hand; the force from
# the contact simulation, no CAN), the memory takes the result, and the planner asks the
# whole-body IK for Fig. 10's configurations on the verified hold (grasp the handrail; grasp it and
# put the right foot on the first step), prints them and writes <run folder>/planner-result.json.
#   build/bin/afford scenario start scenarios/staircase.yaml      # ends when the planner is done
# Follow it with  build/bin/afford memory list;  build/bin/afford topic echo afford/verification/result
scenario: staircase
description: look around, press on the handrail, plan Fig. 10 on the verified hold
dds: {transport: "shm,udp"}   # domain: AFFORD_DOMAIN, else 0
# Every run leaves <run folder>/recording.mcap (docs/recording.md): the wrist's wrench, the robot's
# state, the statechart's transitions and the verification results. `afford bag info` lists it,
# Foxglove opens it, `afford play` replays it.
record:
  topics: [afford/ft/wrench, afford/robot/state, afford/statechart/transitions,
           afford/verification/result]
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
  - name: robot
    executable: afford-sim-robot
    params: {stance: [0.65, -0.25, 0], posture: [neck_pitch=0.8]}
  - name: contact
    executable: afford-sim-contact
    params: {scene: "${scenario_dir}/../components/sim/scenes/staircase.yaml"}
  - name: camera
    executable: afford-sim-camera
    params: {scene: "${scenario_dir}/../components/sim/scenes/staircase.yaml", mount: head_camera, rate_hz: 1}
  - name: perception
    executable: afford-perception
  - name: affordances
    executable: afford-affordances
    after: [fuse_right_hand, fuse_right_foot]
    params:
      maps: ["${cache_dir}/armar4_like-right_hand-coarse.afrm", "${cache_dir}/armar4_like-right_foot-coarse.afrm",
             "${cache_dir}/armar4_like-right_hand-coarse-fused.afrm", "${cache_dir}/armar4_like-right_foot-coarse-fused.afrm"]
  - name: memory
    executable: afford-memory
  - name: ik
    executable: afford-ik
  # Look around: the treads at the feet, the handrail on the right, up the stairs, 2 s at each
  # (clouds at 1 Hz).
  - name: scan
    executable: afford
    task: true
    after: [robot, camera, perception, affordances, memory]
    args: [robot, look, "--view=0,0.8,0.3", "--view=-0.5,0.8,0.3", "--view=-0.6,0.4,0", "--view=-0.3,0.3,0", --dwell, "2"]
  # Then press on every reachable handrail hold the memory holds (its ids): the wrench straight
  # from the contact simulation (the CAN path is the swing door's, docs/statecharts.md). The
  # simulation's 100 Hz wrench paused over 0.1 s at times with the head camera, perception and the
  # memory busy on 2 cores (a "wrench stale" abort); 0.3 s without one is 6 mm of hand travel at
  # the push's top speed (0.02 m/s), within d_max (10 mm).
  - name: verify
    executable: afford-verify
    task: true
    after: [scan, ik, robot, contact]
    params_file: "${scenario_dir}/../statecharts/verification/verification.yaml"
    params: {hypotheses_topic: afford/memory/hypotheses, primitives_topic: afford/memory/primitives,
             wrench_topic: afford/sim/ft/applied_wrench, affordances: [hold],
             auto_verify: true, exit_when_done: true, wrench_timeout: 0.3}
  - name: belief
    executable: afford
    task: true
    after: [verify]
    args: [memory, list]
  # Fig. 10 on what held: the verified hold of the right hand, with the right foot on the first tread.
  - name: planner
    executable: afford-planner
    after: [belief, ik]
    params: {hypotheses_topic: afford/memory/hypotheses, primitives_topic: afford/memory/primitives,
             goals: ["grasp=hold:right_hand:verified",
                     "grasp_and_step=hold:right_hand:verified+support:right_foot:z=0.1..0.3"],
             time_budget: 15, max_seeds: 40}
    # Per goal: 15 s and 40 starts at most. The step onto the first tread keeps the 0.24 m sole 1 cm
    # inside the 0.28 m going: 2-13 starts and 1-3 s idle, several times that on a loaded PC.
    restart: never
    ends_scenario: true
  # The live 3D view: open http://127.0.0.1:8765/ (docs/viewer.md; Foxglove connects to
  # ws://127.0.0.1:8765). With that port taken (another scenario's viewer) it takes a free one and
  # logs it: <run folder>/viewer.log says "serving http://...".
  - name: viewer
    executable: afford-viewer
    # the maps the page may show on demand (its panel's "Reachability maps")
    params:
      port_if_busy: any
      maps: ["${cache_dir}/armar4_like-right_hand-coarse.afrm",
             "${cache_dir}/armar4_like-right_foot-coarse.afrm",
             "${cache_dir}/armar4_like-right_hand-coarse-fused.afrm",
             "${cache_dir}/armar4_like-right_foot-coarse-fused.afrm"]
    required: false
