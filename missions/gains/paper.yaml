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
  kp_heading: 252.504
  ki_heading: 97.9463
  kd_heading: 25.2354
  kp_speed: 26.4858
  ki_speed: 22.7558
  kd_speed: 0.0210318
  ff_heading: 1.0
  ff_speed: 0.6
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
    iterations: 26
    gamma: -0.0226267
    used: optimum
    design_objectives:
      iae_heading: 0.136153
      overshoot_heading: 0.0304388
      effort_heading: 232.898
      iae_speed: 0.540241
      overshoot_speed: 0.0
      effort_speed: 95.8732
    design_objectives_fixed:
      iae_heading: 0.13886
      overshoot_heading: 0.0340815
      effort_heading: 247.663
      iae_speed: 0.64217
      overshoot_speed: 0.0721399
      effort_speed: 102.54
    real_dynamics_scale:
      heading: 0.75
      speed: 1.0
    real_dynamics_iae_ratio: 0.539561
  - friction: 0.625
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 14
    gamma: -0.0519344
    used: optimum
    design_objectives:
      iae_heading: 0.141468
      overshoot_heading: 0.0193771
      effort_heading: 225.914
      iae_speed: 0.524041
      overshoot_speed: 0.0
      effort_speed: 92.9983
    design_objectives_fixed:
      iae_heading: 0.142288
      overshoot_heading: 0.0338149
      effort_heading: 246.005
      iae_speed: 0.613744
      overshoot_speed: 0.0529253
      effort_speed: 101.43
    real_dynamics_scale:
      heading: 0.75
      speed: 0.75
    real_dynamics_iae_ratio: 0.532017
  - friction: 0.75
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 19
    gamma: -0.0733767
    used: optimum
    design_objectives:
      iae_heading: 0.138269
      overshoot_heading: 0.015669
      effort_heading: 220.804
      iae_speed: 0.512189
      overshoot_speed: 0.0
      effort_speed: 90.895
    design_objectives_fixed:
      iae_heading: 0.141886
      overshoot_heading: 0.0310444
      effort_heading: 243.415
      iae_speed: 0.587493
      overshoot_speed: 0.0341056
      effort_speed: 100.32
    real_dynamics_scale:
      heading: 0.5
      speed: 0.5
    real_dynamics_iae_ratio: 0.612711
  - friction: 0.875
    success: false
    status: 9
    message: Iteration limit reached
    iterations: 60
    gamma: -0.0888017
    used: last_iterate
    design_objectives:
      iae_heading: 0.135967
      overshoot_heading: 0.0135074
      effort_heading: 217.129
      iae_speed: 0.503663
      overshoot_speed: 0.0
      effort_speed: 89.3819
    design_objectives_fixed:
      iae_heading: 0.145455
      overshoot_heading: 0.0310424
      effort_heading: 241.008
      iae_speed: 0.56489
      overshoot_speed: 0.0159808
      effort_speed: 99.2071
    real_dynamics_scale:
      heading: 0.5
      speed: 0.25
    real_dynamics_iae_ratio: 0.69415
  - friction: 1.0
    success: false
    status: 9
    message: Iteration limit reached
    iterations: 60
    gamma: -0.0997133
    used: last_iterate
    design_objectives:
      iae_heading: 0.134339
      overshoot_heading: 0.0115874
      effort_heading: 214.648
      iae_speed: 0.497631
      overshoot_speed: 0.0
      effort_speed: 88.3116
    design_objectives_fixed:
      iae_heading: 0.149218
      overshoot_heading: 0.031201
      effort_heading: 238.289
      iae_speed: 0.552748
      overshoot_speed: 0.0
      effort_speed: 98.0927
    real_dynamics_scale:
      heading: 0.25
      speed: 0.0
    real_dynamics_iae_ratio: 0.846598
  - friction: 1.125
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 21
    gamma: -0.0365803
    used: optimum
    design_objectives:
      iae_heading: 0.143759
      overshoot_heading: 0.0229865
      effort_heading: 229.573
      iae_speed: 0.532528
      overshoot_speed: 0.0
      effort_speed: 94.5045
    design_objectives_fixed:
      iae_heading: 0.15349
      overshoot_heading: 0.0316231
      effort_heading: 235.117
      iae_speed: 0.607096
      overshoot_speed: 0.0
      effort_speed: 96.9762
    real_dynamics_scale:
      heading: 0.25
      speed: 0.0
    real_dynamics_iae_ratio: 0.852697
  - friction: 1.25
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 18
    gamma: 0.0267863
    used: optimum
    design_objectives:
      iae_heading: 0.148267
      overshoot_heading: 0.0299993
      effort_heading: 239.947
      iae_speed: 0.567554
      overshoot_speed: 0.0
      effort_speed: 100.72
    design_objectives_fixed:
      iae_heading: 0.158815
      overshoot_heading: 0.0324761
      effort_heading: 230.918
      iae_speed: 0.661446
      overshoot_speed: 0.0
      effort_speed: 95.8573
    real_dynamics_scale:
      heading: 0.5
      speed: 0.0
    real_dynamics_iae_ratio: 0.751294
  - friction: 1.375
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 14
    gamma: 0.0761461
    used: optimum
    design_objectives:
      iae_heading: 0.150027
      overshoot_heading: 0.0305737
      effort_heading: 241.029
      iae_speed: 0.594837
      overshoot_speed: 0.0
      effort_speed: 105.562
    design_objectives_fixed:
      iae_heading: 0.165885
      overshoot_heading: 0.0339736
      effort_heading: 225.891
      iae_speed: 0.7158
      overshoot_speed: 0.0
      effort_speed: 94.7358
    real_dynamics_scale:
      heading: 0.75
      speed: 0.0
    real_dynamics_iae_ratio: 0.641483
  - friction: 1.5
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 16
    gamma: 0.119061
    used: optimum
    design_objectives:
      iae_heading: 0.148926
      overshoot_heading: 0.0291776
      effort_heading: 241.605
      iae_speed: 0.618558
      overshoot_speed: 0.0
      effort_speed: 109.772
    design_objectives_fixed:
      iae_heading: 0.173944
      overshoot_heading: 0.0333351
      effort_heading: 219.509
      iae_speed: 0.770158
      overshoot_speed: 0.0
      effort_speed: 93.6117
    real_dynamics_scale:
      heading: 1.0
      speed: 1.0
    real_dynamics_iae_ratio: 0.513243
  reset_by_final_check: []
  sqp_delta_table:
  - - 17.4158
    - -2.37867
    - -5.26833
    - -1.03722
    - 2.11521
    - -0.00748573
    - -0.131982
    - -0.518799
  - - 54.9587
    - -38.1784
    - 10.758
    - -2.13755
    - 5.59154
    - -0.00712631
    - 0.00126217
    - -0.518799
  - - 85.8139
    - -52.0137
    - 17.8826
    - -2.76209
    - 8.74665
    - -0.00693341
    - -0.00474132
    - -0.518799
  - - 98.3345
    - -60.1857
    - 21.7381
    - -3.02191
    - 11.6738
    - -0.0064404
    - 0.0517313
    - -0.518799
  - - 106.406
    - -64.1643
    - 23.6014
    - -3.00616
    - 14.434
    - -0.00475183
    - 0.0176763
    - -0.518799
  - - 35.7118
    - -26.3579
    - 7.65101
    - 1.41255
    - 13.8735
    - -0.00543824
    - 0.0929446
    - -0.518718
  - - 0.0771763
    - -0.0709081
    - 0.0154428
    - 5.62104
    - 12.4319
    - -0.00450485
    - 0.00020534
    - -0.48189
  - - 0.0560136
    - -0.0514714
    - 0.0112077
    - 8.93681
    - 11.3572
    - -0.00436647
    - 0.000149035
    - -0.441647
  - - 0.0441799
    - -0.0406005
    - 0.00883973
    - 11.8069
    - 10.3411
    - -0.00422967
    - 0.00011755
    - -0.399646
  delta_table:
  - - 13.0618
    - -40.9625
    - -3.95125
    - -1.03722
    - 2.11521
    - -0.00748573
    - 0.551013
    - -0.518799
  - - 41.2191
    - -28.6338
    - 3.0214
    - 8.99115
    - 4.19366
    - -0.00534473
    - 0.150947
    - -0.179099
  - - 42.9069
    - -26.0068
    - 3.89421
    - 9.21327
    - 8.92448
    - -0.0034667
    - 0.164296
    - -0.159399
  - - 49.1672
    - -30.0929
    - 10.8691
    - 15.136
    - 2.91845
    - -0.0016101
    - 0.0972942
    - 0.054586
  - - 26.6016
    - -16.0411
    - 5.90035
    - 15.8915
    - 4.55116
    - 0.0
    - 0.00441906
    - 0.0
  - - 8.92796
    - -6.58946
    - 1.91275
    - 10.5943
    - 9.10231
    - 0.0
    - -0.0600972
    - -0.0666667
  - - 0.0385882
    - -0.035454
    - 0.00772142
    - 10.5943
    - 4.55116
    - 0.0
    - -0.0998973
    - 2.77556e-17
  - - 0.0420102
    - -0.0386036
    - 0.00840581
    - 5.29716
    - 9.10231
    - 0.0
    - -0.06807
    - -0.0436364
  - - 0.0441799
    - -0.0406005
    - 0.00883973
    - 11.8069
    - 14.8923
    - -0.00422967
    - 0.00011755
    - -0.0396456
