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
  kp_heading: 760.302
  ki_heading: 503.793
  kd_heading: 87.176
  kp_speed: 33.3333
  ki_speed: 27.9729
  kd_speed: 1.1483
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
  integral_approach_rate: 2.0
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
      heading+30@1.0:iae_heading: 0.0922123
      heading+30@1.0:overshoot_heading: 0.0
      heading-30@1.0:iae_heading: 0.0922123
      heading-30@1.0:overshoot_heading: 0.0
      heading+10@0.5:iae_heading: 0.0288271
      heading+10@0.5:overshoot_heading: 0.0
      heading-60@1.5:iae_heading: 0.224261
      heading-60@1.5:overshoot_heading: 0.0
      speed0-1.5:iae_speed: 0.162916
      speed0-1.5:overshoot_speed: 0.0
      speed0-0.5:iae_speed: 0.0587955
      speed0-0.5:overshoot_speed: 0.0
      speed1.0-2.0:iae_speed: 0.0969558
      speed1.0-2.0:overshoot_speed: 0.0
      speed1.5-0.5:iae_speed: 0.108511
      speed1.5-0.5:overshoot_speed: 9.56685e-10
      leader:iae_heading: 0.0171395
      follower:iae_heading: 0.1502
      follower:iae_speed: 0.167831
      effort_heading: 6194.78
      effort_speed: 1037.85
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.260271
      heading+30@1.0:overshoot_heading: 0.0274692
      heading-30@1.0:iae_heading: 0.260271
      heading-30@1.0:overshoot_heading: 0.0274692
      heading+10@0.5:iae_heading: 0.142924
      heading+10@0.5:overshoot_heading: 0.0827844
      heading-60@1.5:iae_heading: 0.437634
      heading-60@1.5:overshoot_heading: 0.0138277
      speed0-1.5:iae_speed: 0.206992
      speed0-1.5:overshoot_speed: 0.0
      speed0-0.5:iae_speed: 0.0785496
      speed0-0.5:overshoot_speed: 0.0
      speed1.0-2.0:iae_speed: 0.119893
      speed1.0-2.0:overshoot_speed: 0.0
      speed1.5-0.5:iae_speed: 0.142682
      speed1.5-0.5:overshoot_speed: 1.51489e-09
      leader:iae_heading: 0.0273699
      follower:iae_heading: 0.400029
      follower:iae_speed: 0.167752
      effort_heading: 4576.14
      effort_speed: 727.588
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
      mean_iae_ratio: 1.00184
      worst_iae_ratio: 1.48885
      worst_case: speed1.0-2.0 at friction 0.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 0 deg
    - heading: 'off'
      speed: 0.0
      ramp: 0.0
      no_worse: false
      mean_iae_ratio: 0.898627
      worst_iae_ratio: 1.11241
      worst_case: speed1.0-2.0 at friction 0.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 0 deg
    - heading: 0.0
      speed: 'off'
      ramp: 0.0
      no_worse: false
      mean_iae_ratio: 0.9715
      worst_iae_ratio: 1.48885
      worst_case: speed1.0-2.0 at friction 0.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 0 deg
    - heading: 0.0
      speed: 0.0
      ramp: 0.0
      no_worse: false
      mean_iae_ratio: 0.868726
      worst_iae_ratio: 1.11241
      worst_case: speed1.0-2.0 at friction 0.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 0 deg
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
