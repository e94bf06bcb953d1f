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
  kp_heading: 129.188
  ki_heading: 132.213
  kd_heading: 22.3415
  kp_speed: 22.1669
  ki_speed: 32.3423
  kd_speed: 0.0210318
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
    gamma: 0.0774179
    used: optimum
    design_objectives:
      iae_heading: 0.393548
      overshoot_heading: 0.044098
      effort_heading: 118.107
      iae_speed: 0.73584
      overshoot_speed: 0.0
      effort_speed: 81.2003
    design_objectives_fixed:
      iae_heading: 0.463384
      overshoot_heading: 0.0982092
      effort_heading: 110.051
      iae_speed: 0.853707
      overshoot_speed: 0.0
      effort_speed: 75.3657
  points:
  - friction: 0.5
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 13
    gamma: 0.107031
    used: optimum
    design_objectives:
      iae_heading: 0.308008
      overshoot_heading: 0.0476162
      effort_heading: 130.749
      iae_speed: 0.581287
      overshoot_speed: 0.0
      effort_speed: 89.8912
    design_objectives_fixed:
      iae_heading: 0.362959
      overshoot_heading: 0.0907917
      effort_heading: 129.257
      iae_speed: 0.581287
      overshoot_speed: 0.0
      effort_speed: 85.9006
    real_dynamics_scale:
      heading: 1.0
      speed: 0.0
  - friction: 0.625
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 12
    gamma: 0.0750678
    used: optimum
    design_objectives:
      iae_heading: 0.316602
      overshoot_heading: 0.0466293
      effort_heading: 126.974
      iae_speed: 0.619925
      overshoot_speed: 0.0
      effort_speed: 87.2958
    design_objectives_fixed:
      iae_heading: 0.350795
      overshoot_heading: 0.0776361
      effort_heading: 126.145
      iae_speed: 0.619925
      overshoot_speed: 0.0
      effort_speed: 84.727
    real_dynamics_scale:
      heading: 0.75
      speed: 0.0
  - friction: 0.75
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 20
    gamma: 0.0472192
    used: optimum
    design_objectives:
      iae_heading: 0.333807
      overshoot_heading: 0.0457193
      effort_heading: 123.684
      iae_speed: 0.658563
      overshoot_speed: 0.0
      effort_speed: 85.0345
    design_objectives_fixed:
      iae_heading: 0.341312
      overshoot_heading: 0.0646385
      effort_heading: 122.869
      iae_speed: 0.658563
      overshoot_speed: 0.0
      effort_speed: 83.5525
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
  - friction: 0.875
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 10
    gamma: 0.0223927
    used: optimum
    design_objectives:
      iae_heading: 0.356878
      overshoot_heading: 0.0448652
      effort_heading: 120.752
      iae_speed: 0.697201
      overshoot_speed: 0.0
      effort_speed: 83.0186
    design_objectives_fixed:
      iae_heading: 0.356878
      overshoot_heading: 0.0529059
      effort_heading: 120.012
      iae_speed: 0.697201
      overshoot_speed: 0.0
      effort_speed: 82.3768
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
  - friction: 1.0
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 7
    gamma: -7.87347e-05
    used: optimum
    design_objectives:
      iae_heading: 0.393514
      overshoot_heading: 0.0440939
      effort_heading: 118.097
      iae_speed: 0.735782
      overshoot_speed: 0.0
      effort_speed: 81.1939
    design_objectives_fixed:
      iae_heading: 0.393548
      overshoot_heading: 0.044098
      effort_heading: 118.107
      iae_speed: 0.73584
      overshoot_speed: 0.0
      effort_speed: 81.2003
    real_dynamics_scale:
      heading: 1.0
      speed: 1.0
  - friction: 1.125
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 13
    gamma: 0.0100791
    used: optimum
    design_objectives:
      iae_heading: 0.397514
      overshoot_heading: 0.03807
      effort_heading: 119.298
      iae_speed: 0.743256
      overshoot_speed: 0.0
      effort_speed: 82.0187
    design_objectives_fixed:
      iae_heading: 0.434734
      overshoot_heading: 0.0381742
      effort_heading: 116.23
      iae_speed: 0.774478
      overshoot_speed: 0.0
      effort_speed: 80.0234
    real_dynamics_scale:
      heading: 1.0
      speed: 1.0
  - friction: 1.25
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 9
    gamma: 0.0202882
    used: optimum
    design_objectives:
      iae_heading: 0.401532
      overshoot_heading: 0.0333089
      effort_heading: 120.504
      iae_speed: 0.750769
      overshoot_speed: 0.0
      effort_speed: 82.8477
    design_objectives_fixed:
      iae_heading: 0.470227
      overshoot_heading: 0.0334652
      effort_heading: 113.47
      iae_speed: 0.813117
      overshoot_speed: 0.0
      effort_speed: 78.8467
    real_dynamics_scale:
      heading: 1.0
      speed: 1.0
  - friction: 1.375
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 7
    gamma: 0.0304571
    used: optimum
    design_objectives:
      iae_heading: 0.405534
      overshoot_heading: 0.028686
      effort_heading: 121.705
      iae_speed: 0.758251
      overshoot_speed: 0.0
      effort_speed: 83.6734
    design_objectives_fixed:
      iae_heading: 0.502351
      overshoot_heading: 0.028875
      effort_heading: 110.216
      iae_speed: 0.851755
      overshoot_speed: 0.0
      effort_speed: 77.6714
    real_dynamics_scale:
      heading: 1.0
      speed: 1.0
  - friction: 1.5
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 12
    gamma: 0.0405572
    used: optimum
    design_objectives:
      iae_heading: 0.409509
      overshoot_heading: 0.0241786
      effort_heading: 122.897
      iae_speed: 0.765683
      overshoot_speed: 0.0
      effort_speed: 84.4936
    design_objectives_fixed:
      iae_heading: 0.533319
      overshoot_heading: 0.0243977
      effort_heading: 106.795
      iae_speed: 0.890394
      overshoot_speed: 0.0
      effort_speed: 76.4987
    real_dynamics_scale:
      heading: 1.0
      speed: 1.0
