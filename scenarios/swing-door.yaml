# The swing-door experiment (Fig. 12): two wings, the left locked, the right free; the robot at
# (0.9, 0) pushes on each lean hypothesis and keeps or rejects it by the force at its wrist, read
# through the CAN driver from the simulated ATI board. Needs a CAN interface: on a PC without CAN
# hardware a virtual one (modprobe vcan; ip link add vcan0 type vcan; ip link set vcan0 up); where
# the kernel has none, inside the vcan VM (docs/statecharts.md). Follow it with
#   build/bin/afford topic echo afford/statechart/transitions;  results: afford/verification/result
scenario: swing-door
description: force-based verification of lean hypotheses on a swing door, forces over CAN (Fig. 12)
components:
  - name: map_right_hand
    executable: afford
    task: true
    args: [reachability, generate, --robot, "${scenario_dir}/../components/robot/models/armar4_like/armar4_like.yaml",
           --eef, right_hand, --coarse, -j, "2", -q, --resume,
           -o, "${cache_dir}/armar4_like-right_hand-coarse.afrm"]
  - name: robot
    executable: afford-sim-robot
    params: {stance: [0.9, 0, 0]}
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
    params: {scene: "${scenario_dir}/../components/sim/scenes/swing-door.yaml", camera: robot_head, rate_hz: 0.5}
  - name: perception
    executable: afford-perception
  - name: affordances
    executable: afford-affordances
    after: [map_right_hand]
    params: {maps: ["${cache_dir}/armar4_like-right_hand-coarse.afrm"]}
  - name: verify
    executable: afford-verify
    after: [affordances, ik, robot, ft_driver]
    params_file: ../statecharts/verification/verification.yaml
    params: {auto_verify: true, exit_when_done: true}
    restart: never
    ends_scenario: true
