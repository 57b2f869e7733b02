# Table 1 of Kaiser et al. (IJHR 2015) with the constants chosen for the bundled robot (armar4_like:
# palm 0.10 x 0.09 m, sole 0.22 x 0.10 m, hand aperture up to ~0.11 m). docs/affordances.md gives
# the reasoning behind each value.
tolerance_deg: 15            # "n points into the same direction as z_world" within 15 deg
rules:
  # Support: a horizontal plane facing up at least a foot's sole and some margin (lambda_1).
  - affordance: support
    surface: planar
    normal: up
    area_m2: [0.03, .inf]
    end_effectors: [hand, foot]
    eef_axis: z
    along: normal
  # Lean: a vertical plane large enough for a palm with margin (lambda_2).
  - affordance: lean
    surface: planar
    normal: horizontal
    area_m2: [0.05, .inf]
    end_effectors: [hand]
    eef_axis: z
    along: normal
  # Grasp (planar): a small face a hand can close on, e.g. the side of a box (lambda_3, lambda_4).
  - affordance: grasp
    surface: planar
    normal: any
    area_m2: [0.002, 0.04]
    end_effectors: [hand]
    eef_axis: z
    along: normal
  # Grasp (curved): a short cylinder a hand closes around: cans, mugs, bottles (lambda_5..7).
  - affordance: grasp
    surface: curved
    radius_m: [0.015, 0.05]
    length_m: [0.0, 0.35]
    end_effectors: [hand]
    eef_axis: y
    along: axis
  # Hold: a long thin cylinder: handrails (building codes: 32-50 mm grip diameter), bars (lambda_8..10).
  - affordance: hold
    surface: curved
    radius_m: [0.015, 0.035]
    length_m: [0.3, .inf]
    end_effectors: [hand]
    eef_axis: y
    along: axis
