# afford-verify's parameters for the swing-door experiment (Fig. 12), with their defaults:
#   afford-verify --params statecharts/verification/verification.yaml
# Units: N, m, s. The chart is the shipped verification.scxml unless `chart` names another.
# The chart's <data> (verification.scxml documents each one):
data:
  - f_contact_n=3          # contact is felt above this force
  - f_min_n=20             # a surface that resists this is verified
  - f_max_n=60             # never push harder: abort
  - d_max_m=0.01           # more give than this while pushing: rejected
  - pre_contact_m=0.05     # the pre-contact pose: this far off the surface
  - approach_beyond_m=0.02 # approach this far past it before giving up
  - approach_speed_mps=0.01
  - push_rate_nps=20       # force ramp of the push
  - plan_timeout_s=15     # 3 plans (ik_attempts) x 2 IK requests x ik_time_budget
  - move_timeout_s=15
  - approach_timeout_s=10
  - push_timeout_s=5
  - retract_timeout_s=15
# The host (afford::verification::Params):
admittance: 0.0005         # push speed per N of force error (m/(N s))
push_speed_max: 0.02       # m/s
retract_speed: 0.05        # m/s
command_horizon_s: 0.05    # a Cartesian command runs this long unless renewed
wrench_timeout: 0.1        # no wrench this long while trying: stale
edge_margin: 0.1           # push this far inside a plane's extent
via_offset: 0.2            # the via pose, further off the surface than the pre-contact pose
approach_steps: 4          # IK steps from the via to the pre-contact pose
joint_speed: 0.5           # rad/s the joint motions are timed for
ik_time_budget: 2.0        # s per IK request
ik_attempts: 3             # plans tried (each on another random stream) before IK failed
scene_collisions: true     # the IK keeps poses and joint motions out of the frame's primitives
scene_wait_s: 30.0         # auto_verify waits this long for hypotheses with their frame's primitives
affordances: [lean, support]
auto_verify: false         # true: verify every reachable hypothesis of the first message, unasked
exit_when_done: false
