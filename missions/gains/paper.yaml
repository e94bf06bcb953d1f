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
    iterations: 1
    gamma: 0.0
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
      heading: 0.75
      speed: 1.0
    real_dynamics_iae_ratio: 0.378811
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
    real_dynamics_iae_ratio: 0.497068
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
      heading: 0.5
      speed: 1.0
    real_dynamics_iae_ratio: 0.481162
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
      heading: 0.5
      speed: 0.5
    real_dynamics_iae_ratio: 0.432696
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
      heading: 0.25
      speed: 0.5
    real_dynamics_iae_ratio: 0.466583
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
      speed: 0.25
    real_dynamics_iae_ratio: 0.524476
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
      speed: 0.25
    real_dynamics_iae_ratio: 0.716937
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
    real_dynamics_iae_ratio: 0.859559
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
    real_dynamics_iae_ratio: 0.902425
  reset_by_final_check: []
  sqp_delta_table:
  - - -21.6782
    - -69.6056
    - -9.98196
    - -6.74828
    - 11.8851
    - -0.00630893
    - -0.398659
    - -0.864665
  - - 178.365
    - -84.6907
    - 58.9179
    - -5.45567
    - 8.82461
    - -0.000154283
    - -0.267788
    - -0.50179
  - - 172.063
    - -84.6907
    - 56.7043
    - -5.68311
    - 9.4203
    - -0.000127942
    - -0.231961
    - -0.449376
  - - -22.7912
    - -66.5631
    - -13.765
    - -8.40087
    - 20.0614
    - -0.00625695
    - -0.615325
    - -0.864665
  - - -21.0918
    - -66.2539
    - -14.6297
    - -8.61577
    - 22.7951
    - -0.00594381
    - -0.636872
    - -0.864665
  - - -19.9835
    - -65.8404
    - -15.6471
    - -8.53953
    - 24.5338
    - -0.0059155
    - -0.643024
    - -0.864665
  - - -11.9043
    - -60.4584
    - -15.9006
    - -7.72792
    - 23.1012
    - -0.00638696
    - -0.661302
    - -0.864665
  - - -9.17413
    - -58.4248
    - -16.192
    - -6.57446
    - 21.5476
    - -0.00651144
    - -0.639222
    - -0.864665
  - - 3.17369
    - -39.4905
    - -12.5449
    - -0.389471
    - 17.8182
    - -0.00499552
    - -0.54336
    - -0.857125
  delta_table:
  - - -16.2587
    - -52.2042
    - -7.48647
    - 14.4403
    - 11.8851
    - -0.00630893
    - -0.0489941
    - -0.864665
  - - 133.774
    - -63.518
    - 44.1884
    - 15.733
    - 8.82461
    - -0.000154283
    - -0.0508409
    - -0.50179
  - - 122.104
    - -42.3453
    - 28.3522
    - 10.2084
    - 9.4203
    - -0.000127942
    - 0.050686
    - -0.449376
  - - -11.3956
    - -33.2816
    - -6.8825
    - 16.9882
    - 10.0307
    - -0.00312848
    - -0.236234
    - -0.360904
  - - 30.7991
    - -16.5635
    - -3.65744
    - 11.5836
    - 11.3976
    - -0.0029719
    - -0.159218
    - -0.432332
  - - -4.99588
    - -16.4601
    - -8.95885
    - 13.7566
    - 6.13345
    - -0.00147887
    - -0.244089
    - -0.2995
  - - 36.0721
    - 0.0
    - 0.0
    - 8.66233
    - 10.3265
    - -0.00159674
    - -0.2
    - -0.366166
  - - 0.0
    - 0.0
    - -5.04707
    - 10.5943
    - 4.55116
    - 0.0
    - -0.272727
    - -0.272727
  - - 0.0
    - 0.0
    - -5.04707
    - 10.5943
    - 4.55116
    - 0.0
    - -0.333333
    - -0.333333
