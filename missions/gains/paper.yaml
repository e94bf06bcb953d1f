# Controller gains written by `uucv tune --seed 0` (agents/tune.py). Do not edit.
format: uucv-gains/1
provenance:
  command: uucv tune --seed 0
  seed: 0
  tool: agents.tune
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
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 29
    gamma: -0.147037
    used: optimum
    design_objectives:
      iae_heading: 0.177031
      overshoot_heading: 0.0215584
      effort_heading: 178.282
      iae_speed: 0.530408
      overshoot_speed: 0.0483535
      effort_speed: 86.6929
    design_objectives_fixed:
      iae_heading: 0.186821
      overshoot_heading: 0.0659701
      effort_heading: 216.128
      iae_speed: 0.746483
      overshoot_speed: 0.136134
      effort_speed: 106.057
    real_dynamics_scale:
      heading: 1.0
      speed: 1.0
  - friction: 0.625
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 13
    gamma: -0.115605
    used: optimum
    design_objectives:
      iae_heading: 0.183554
      overshoot_heading: 0.00488796
      effort_heading: 184.852
      iae_speed: 0.549954
      overshoot_speed: 0.0502762
      effort_speed: 89.8876
    design_objectives_fixed:
      iae_heading: 0.188422
      overshoot_heading: 0.0609807
      effort_heading: 214.116
      iae_speed: 0.713805
      overshoot_speed: 0.116203
      effort_speed: 104.954
    real_dynamics_scale:
      heading: 0.75
      speed: 1.0
  - friction: 0.75
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 46
    gamma: -0.121419
    used: optimum
    design_objectives:
      iae_heading: 0.182348
      overshoot_heading: 0.00432549
      effort_heading: 183.637
      iae_speed: 0.546339
      overshoot_speed: 0.0499203
      effort_speed: 89.2967
    design_objectives_fixed:
      iae_heading: 0.19445
      overshoot_heading: 0.0598226
      effort_heading: 212.677
      iae_speed: 0.681891
      overshoot_speed: 0.0963862
      effort_speed: 103.85
    real_dynamics_scale:
      heading: 0.75
      speed: 1.0
  - friction: 0.875
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 20
    gamma: -0.202953
    used: optimum
    design_objectives:
      iae_heading: 0.165426
      overshoot_heading: 0.0161378
      effort_heading: 166.595
      iae_speed: 0.495637
      overshoot_speed: 0.0449688
      effort_speed: 81.0098
    design_objectives_fixed:
      iae_heading: 0.200863
      overshoot_heading: 0.0587083
      effort_heading: 211.012
      iae_speed: 0.651126
      overshoot_speed: 0.0767335
      effort_speed: 102.744
    real_dynamics_scale:
      heading: 1.0
      speed: 1.0
  - friction: 1.0
    success: false
    status: 9
    message: Iteration limit reached
    iterations: 60
    gamma: -0.215905
    used: last_iterate
    design_objectives:
      iae_heading: 0.162737
      overshoot_heading: 0.0133613
      effort_heading: 163.888
      iae_speed: 0.487583
      overshoot_speed: 0.0441946
      effort_speed: 79.6933
    design_objectives_fixed:
      iae_heading: 0.207548
      overshoot_heading: 0.0576966
      effort_heading: 209.015
      iae_speed: 0.621842
      overshoot_speed: 0.0573454
      effort_speed: 101.637
    real_dynamics_scale:
      heading: 1.0
      speed: 1.0
  - friction: 1.125
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 9
    gamma: -0.224194
    used: optimum
    design_objectives:
      iae_heading: 0.161017
      overshoot_heading: 0.0119875
      effort_heading: 162.155
      iae_speed: 0.482429
      overshoot_speed: 0.0391942
      effort_speed: 78.8509
    design_objectives_fixed:
      iae_heading: 0.214333
      overshoot_heading: 0.0569155
      effort_heading: 206.492
      iae_speed: 0.594729
      overshoot_speed: 0.0383464
      effort_speed: 100.529
    real_dynamics_scale:
      heading: 0.25
      speed: 0.5
  - friction: 1.25
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 54
    gamma: -0.222323
    used: optimum
    design_objectives:
      iae_heading: 0.161405
      overshoot_heading: 0.0129316
      effort_heading: 162.546
      iae_speed: 0.483592
      overshoot_speed: 0.0209346
      effort_speed: 79.041
    design_objectives_fixed:
      iae_heading: 0.221068
      overshoot_heading: 0.0566702
      effort_heading: 203.586
      iae_speed: 0.570938
      overshoot_speed: 0.0199808
      effort_speed: 99.4176
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
  - friction: 1.375
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 11
    gamma: -0.214641
    used: optimum
    design_objectives:
      iae_heading: 0.163
      overshoot_heading: 0.0130587
      effort_heading: 164.152
      iae_speed: 0.488369
      overshoot_speed: 0.00420168
      effort_speed: 79.8218
    design_objectives_fixed:
      iae_heading: 0.228744
      overshoot_heading: 0.0575938
      effort_heading: 200.068
      iae_speed: 0.553906
      overshoot_speed: 0.00296275
      effort_speed: 98.3043
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
  - friction: 1.5
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 26
    gamma: -0.123397
    used: optimum
    design_objectives:
      iae_heading: 0.181937
      overshoot_heading: 0.0239883
      effort_heading: 183.223
      iae_speed: 0.545108
      overshoot_speed: 0.0
      effort_speed: 89.0956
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
