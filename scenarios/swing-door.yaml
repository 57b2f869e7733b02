# The swing-door experiment (Fig. 11-12 of Kaiser et al., IJHR 2015): two wings, the left locked,
# the right free; the robot stands at (0.9, 0) before them. The loop of Fig. 11: it looks around
# (a head scan of 3 views; its head camera's pose from its kinematics), afford-memory builds what it
# believes from every view, afford-verify pushes on each lean hypothesis and keeps or rejects it by
# the force at its wrist, read through the CAN driver from the simulated ATI board; the memory takes
# the results; after a second head scan both wings keep their states, and the planner leans on the
# verified (locked) wing only. Needs a CAN interface: on a PC without CAN hardware a virtual one
# (modprobe vcan; ip link add vcan0 type vcan; ip link set vcan0 up); where the kernel has none,
# inside the vcan VM (docs/statecharts.md). Follow it with
#   build/bin/afford topic echo afford/statechart/transitions;  build/bin/afford memory list
# results: afford/verification/result, the belief, <run folder>/planner-result.json
scenario: swing-door
description: look around, verify the lean hypotheses by touch (forces over CAN), plan on what held (Fig. 11-12)
# Every run leaves <run folder>/recording.mcap (docs/recording.md): the wrist's wrench, the robot's
# state, the statechart's transitions and the verification results. `afford bag info` lists it,
# Foxglove opens it, `afford play` replays it.
record:
  topics: [afford/ft/wrench, afford/robot/state, afford/statechart/transitions,
           afford/verification/result]
components:
  - name: map_right_hand
    executable: afford
    task: true
    args: [reachability, generate, --robot, "${scenario_dir}/../components/robot/models/armar4_like/armar4_like.yaml",
           --eef, right_hand, --coarse, -j, "2", -q, --resume,
           -o, "${cache_dir}/armar4_like-right_hand-coarse.afrm"]
  - name: robot
    executable: afford-sim-robot
    # The neck pitched 0.8 rad down (its limit): the head camera sees the wings from the floor up.
    params: {stance: [0.9, 0, 0], posture: [neck_pitch=0.8]}
  - name: contact
    executable: afford-sim-contact
    params: {scene: "${scenario_dir}/../components/sim/scenes/swing-door.yaml"}
  - name: ft_board
    executable: afford-ft-sim
    params: {interface: vcan0, source: topic}
  - name: ft_driver
    executable: afford-ft-driver
    params: {interface: vcan0}
  - name: ik
    executable: afford-ik
  - name: camera
    executable: afford-sim-camera
    params: {scene: "${scenario_dir}/../components/sim/scenes/swing-door.yaml", mount: head_camera, rate_hz: 1}
  - name: perception
    executable: afford-perception
  - name: affordances
    executable: afford-affordances
    after: [map_right_hand]
    params: {maps: ["${cache_dir}/armar4_like-right_hand-coarse.afrm"]}
  - name: memory
    executable: afford-memory
  # Look around: right, left, ahead, 2 s at each (clouds at 1 Hz), over the door; once the wrist
  # sensor is up, so that its stream has settled (a CAN PC just booted) when the pushing begins.
  - name: scan
    executable: afford
    task: true
    after: [robot, camera, perception, affordances, memory, ft_driver]
    args: [robot, look, "--view=-0.2,0.8", "--view=0.2,0.8", "--view=0,0.8", --dwell, "2"]
  # Then verify every reachable lean hypothesis the memory holds (its ids); the results go to the
  # memory. A task (with parameters: an afford component run to completion): it ends when its
  # queue is done. The wrist sensor's CAN PC may be another PC:
  # wrenches over Ethernet from an emulated CAN PC came >0.1 s apart at times while the head camera
  # and perception ran on this one; 0.3 s without a wrench is 6 mm of hand travel at the push's
  # top speed (0.02 m/s), within d_max (10 mm).
  - name: verify
    executable: afford-verify
    task: true
    after: [scan, ik, robot, ft_driver]
    params_file: "${scenario_dir}/../statecharts/verification/verification.yaml"
    params: {hypotheses_topic: afford/memory/hypotheses, primitives_topic: afford/memory/primitives,
             auto_verify: true, exit_when_done: true, wrench_timeout: 0.3}
  - name: rescan
    executable: afford
    task: true
    after: [verify]
    args: [robot, look, "--view=0.2,0.8", "--view=-0.2,0.8", "--view=0,0.8", --dwell, "2"]
  - name: belief
    executable: afford
    task: true
    after: [rescan]
    args: [memory, list]
  # Lean on what held: a verified lean hypothesis of the right hand.
  - name: planner
    executable: afford-planner
    after: [belief, ik]
    params: {hypotheses_topic: afford/memory/hypotheses, primitives_topic: afford/memory/primitives,
             goals: ["lean=lean:right_hand:verified"], time_budget: 15, max_seeds: 40}
    restart: never
    ends_scenario: true
  # The live 3D view: open http://127.0.0.1:8765/ (docs/viewer.md; Foxglove connects to
  # ws://127.0.0.1:8765). With that port taken (another scenario's viewer) it takes a free one and
  # logs it: <run folder>/viewer.log says "serving http://...".
  - name: viewer
    executable: afford-viewer
    # the map the page may show on demand (its panel's "Reachability maps")
    params: {port_if_busy: any, maps: ["${cache_dir}/armar4_like-right_hand-coarse.afrm"]}
    required: false
