# Controller gains written by `uucv tune --quick --seed 0` (agents/tune.py). Do not edit.
format: uucv-gains/1
provenance:
  command: uucv tune --quick --seed 0
  seed: 0
  tool: agents.tune
  grid:
  - 0.5
  - 1.0
  - 1.5
  verify_slopes_deg:
  - 0.0
  - 36.0
adaptive: true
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
  kp_heading: 180.36
  ki_heading: 97.9463
  kd_heading: 25.2354
  kp_speed: 26.4858
  ki_speed: 22.7558
  kd_speed: 0.0210318
  ff_heading: 1.0
  ff_speed: 1.0
estimator:
  initial: 1.0
  forgetting: 0.995
  p0: 1.0
  p_max: 10.0
  min_speed: 0.05
  min_yaw_rate: 0.02
  surge_noise: 1.0
  yaw_noise: 1.0
limits:
  integral_limit_heading: 60.0
  integral_limit_speed: 100.0
  accel_filter_tau: 0.05
design:
  fixed:
    friction: 1.0
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 12
    gamma: 0.148123
    used: optimum
    design_objectives:
      iae_heading: 0.207548
      overshoot_heading: 0.0576966
      effort_heading: 209.015
      iae_speed: 0.621842
      overshoot_speed: 0.0573454
      effort_speed: 101.637
    design_objectives_fixed:
      iae_heading: 0.306004
      overshoot_heading: 0.175917
      effort_heading: 183.196
      iae_speed: 0.67702
      overshoot_speed: 0.104986
      effort_speed: 88.5248
  points:
  - friction: 0.5
    success: false
    status: 9
    message: Iteration limit reached
    iterations: 25
    gamma: -0.111221
    used: last_iterate
    design_objectives:
      iae_heading: 0.184465
      overshoot_heading: 0.00581027
      effort_heading: 185.77
      iae_speed: 0.55268
      overshoot_speed: 0.0505373
      effort_speed: 90.3332
    design_objectives_fixed:
      iae_heading: 0.186821
      overshoot_heading: 0.0659701
      effort_heading: 216.128
      iae_speed: 0.746483
      overshoot_speed: 0.136134
      effort_speed: 106.057
    real_dynamics_scale:
      heading: 0.5
      speed: 1.0
  - friction: 1.0
    success: false
    status: 9
    message: Iteration limit reached
    iterations: 25
    gamma: -0.131437
    used: last_iterate
    design_objectives:
      iae_heading: 0.180272
      overshoot_heading: 0.00760191
      effort_heading: 183.207
      iae_speed: 0.531861
      overshoot_speed: 0.0437217
      effort_speed: 86.4696
    design_objectives_fixed:
      iae_heading: 0.207548
      overshoot_heading: 0.0576966
      effort_heading: 209.015
      iae_speed: 0.621842
      overshoot_speed: 0.0573454
      effort_speed: 101.637
    real_dynamics_scale:
      heading: 0.5
      speed: 1.0
  - friction: 1.5
    success: false
    status: 9
    message: Iteration limit reached
    iterations: 25
    gamma: -0.123248
    used: fallback_zero
    design_objectives:
      iae_heading: 0.206599
      overshoot_heading: 0.0555787
      effort_heading: 212.743
      iae_speed: 0.624145
      overshoot_speed: 0.0578835
      effort_speed: 101.624
    design_objectives_fixed:
      iae_heading: 0.240037
      overshoot_heading: 0.0574945
      effort_heading: 196.267
      iae_speed: 0.596239
      overshoot_speed: 0.0
      effort_speed: 97.1884
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
