# Controller gains written by `uucv tune --seed 0` (agents/tune.py). Do not edit.
format: uucv-gains/1
provenance:
  command: uucv tune --seed 0
  seed: 0
  tool: agents.tune
  spec: paper.yaml
  scenarios:
  - heading+30@1.0
  - heading-30@1.0
  - heading+10@0.5
  - heading-60@1.5
  - speed0-1.5
  - speed0-0.5
  - speed1.0-2.0
  - speed1.5-0.5
  - leader
  - follower
  grid:
  - 0.5
  - 0.625
  - 0.75
  - 0.875
  - 1.0
  - 1.125
  - 1.25
  - 1.375
  - 1.5
  verify_slopes_deg:
  - 0.0
  - 18.0
  - 36.0
  converged: true
adaptive: true
compensation_gains: absolute
annfl: ../rules/annfl_paper.fz
plant:
  weight: 100.0
  mass: 3.1081
  inertia: 2.40619
  track_gauge: 1.6
  track_force_limit: 75.0
  mu_x0: 0.1
  mu_phi0: 0.5
  turn_arm: 0.575
  surge_drag: 1.99
  yaw_drag: 2.73526
fixed_gains:
  kp_heading: 370.602
  ki_heading: 74.1204
  kd_heading: 26.1037
  kp_speed: 33.413
  ki_speed: 13.3652
  kd_speed: 0.133558
  ff_heading: 1.0
  ff_speed: 1.0
estimator:
  initial: 1.0
  forgetting: 0.995
  p0: 0.08333333333333333
  min_speed: 0.1
  min_yaw_rate: 0.05
  surge_noise: 1.0
  yaw_noise: 1.0
  gauge_uncertainty: 0.05
  mass_p0: 0.01
  filter_tau: 0.2
  drag_p0: 0.1
  confidence: 0.0
limits:
  integral_limit_heading: 60.0
  integral_limit_speed: 100.0
  accel_filter_tau: 0.05
  integral_band_heading: 0.05
  integral_band_speed: 0.15
design:
  fixed:
    friction: 1.0
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 1
    gamma: 0.0
    used: optimum
    design_objectives:
      heading+30@1.0:iae_heading: 0.0855104
      heading+30@1.0:overshoot_heading: 0.00332501
      heading-30@1.0:iae_heading: 0.0855104
      heading-30@1.0:overshoot_heading: 0.00332501
      heading+10@0.5:iae_heading: 0.0334863
      heading+10@0.5:overshoot_heading: 0.0099309
      heading-60@1.5:iae_heading: 0.209337
      heading-60@1.5:overshoot_heading: 0.00163606
      speed0-1.5:iae_speed: 0.131721
      speed0-1.5:overshoot_speed: 0.00239499
      speed0-0.5:iae_speed: 0.0535903
      speed0-0.5:overshoot_speed: 0.00819616
      speed1.0-2.0:iae_speed: 0.0803842
      speed1.0-2.0:overshoot_speed: 0.00336895
      speed1.5-0.5:iae_speed: 0.0896712
      speed1.5-0.5:overshoot_speed: 0.00419611
      leader:iae_heading: 0.0206951
      follower:iae_heading: 0.145682
      follower:iae_speed: 0.113191
      effort_heading: 2595.52
      effort_speed: 968.596
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.267922
      heading+30@1.0:overshoot_heading: 0.033709
      heading-30@1.0:iae_heading: 0.267922
      heading-30@1.0:overshoot_heading: 0.033709
      heading+10@0.5:iae_heading: 0.150168
      heading+10@0.5:overshoot_heading: 0.100956
      heading-60@1.5:iae_heading: 0.445101
      heading-60@1.5:overshoot_heading: 0.0168461
      speed0-1.5:iae_speed: 0.218669
      speed0-1.5:overshoot_speed: 0.00947729
      speed0-0.5:iae_speed: 0.0907988
      speed0-0.5:overshoot_speed: 0.03698
      speed1.0-2.0:iae_speed: 0.131829
      speed1.0-2.0:overshoot_speed: 0.0132874
      speed1.5-0.5:iae_speed: 0.154772
      speed1.5-0.5:overshoot_speed: 0.0182235
      leader:iae_heading: 0.0280649
      follower:iae_heading: 0.453618
      follower:iae_speed: 0.188184
      effort_heading: 4805.72
      effort_speed: 726.457
  deltas: compensation
  schedule:
    width_heading: 0.0
    width_speed: 0.0
    ramp: 0.0
    candidates:
    - heading: 'off'
      speed: 'off'
      ramp: 0.0
      no_worse: false
      mean_iae_ratio: 1.00933
      worst_iae_ratio: 2.13923
      worst_case: speed1.0-2.0 at friction 0.625, plant weight x1.07 drag x1.2 gauge x1.03, slope 18 deg
    - heading: 'off'
      speed: 0.0
      ramp: 0.0
      no_worse: false
      mean_iae_ratio: 0.831487
      worst_iae_ratio: 1.15758
      worst_case: speed1.0-2.0 at friction 0.625, plant weight x1.07 drag x1.2 gauge x1.03, slope 36 deg
    - heading: 0.0
      speed: 'off'
      ramp: 0.0
      no_worse: false
      mean_iae_ratio: 0.957081
      worst_iae_ratio: 2.13923
      worst_case: speed1.0-2.0 at friction 0.625, plant weight x1.07 drag x1.2 gauge x1.03, slope 18 deg
    - heading: 0.0
      speed: 0.0
      ramp: 0.0
      no_worse: false
      mean_iae_ratio: 0.779202
      worst_iae_ratio: 1.15758
      worst_case: speed1.0-2.0 at friction 0.625, plant weight x1.07 drag x1.2 gauge x1.03, slope 36 deg
  annfl_grid:
  - 0.5
  - 0.525
  - 0.55
  - 0.575
  - 0.6
  - 0.625
  - 0.65
  - 0.675
  - 0.7
  - 0.725
  - 0.75
  - 0.775
  - 0.8
  - 0.825
  - 0.85
  - 0.875
  - 0.9
  - 0.925
  - 0.95
  - 0.975
  - 1.0
  - 1.025
  - 1.05
  - 1.075
  - 1.1
  - 1.125
  - 1.15
  - 1.175
  - 1.2
  - 1.225
  - 1.25
  - 1.275
  - 1.3
  - 1.325
  - 1.35
  - 1.375
  - 1.4
  - 1.425
  - 1.45
  - 1.475
  - 1.5
  delta_table:
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.5
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.475
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.45
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.425
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.4
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.375
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.35
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.325
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.3
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.275
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.25
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.225
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.2
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.175
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.15
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.125
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.1
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.075
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.05
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.025
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.025
    - 0.025
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.05
    - 0.05
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.075
    - 0.075
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.1
    - 0.1
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.125
    - 0.125
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.15
    - 0.15
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.175
    - 0.175
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.2
    - 0.2
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.225
    - 0.225
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.25
    - 0.25
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.275
    - 0.275
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.3
    - 0.3
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.325
    - 0.325
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.35
    - 0.35
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.375
    - 0.375
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.4
    - 0.4
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.425
    - 0.425
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.45
    - 0.45
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.475
    - 0.475
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.5
    - 0.5
