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
  kp_heading: 853.414
  ki_heading: 20.8411
  kd_heading: 38.7551
  kp_speed: 122.636
  ki_speed: 4.59391
  kd_speed: 0.14575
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
  confidence: 3.0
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
      heading+30@1.0:iae_heading: 0.0656781
      heading+30@1.0:overshoot_heading: 0.000551289
      heading-30@1.0:iae_heading: 0.0656781
      heading-30@1.0:overshoot_heading: 0.000551289
      heading+10@0.5:iae_heading: 0.0170025
      heading+10@0.5:overshoot_heading: 0.0014709
      heading-60@1.5:iae_heading: 0.189093
      heading-60@1.5:overshoot_heading: 0.0055359
      speed0-1.5:iae_speed: 0.0401734
      speed0-1.5:overshoot_speed: 0.000537334
      speed0-0.5:iae_speed: 0.0137985
      speed0-0.5:overshoot_speed: 0.00115047
      speed1.0-2.0:iae_speed: 0.0199868
      speed1.0-2.0:overshoot_speed: 0.000881958
      speed1.5-0.5:iae_speed: 0.0209375
      speed1.5-0.5:overshoot_speed: 0.000946831
      leader:iae_heading: 0.0118001
      follower:iae_heading: 0.090223
      follower:iae_speed: 0.0949649
      effort_heading: 3703.81
      effort_speed: 1810.18
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.319712
      heading+30@1.0:overshoot_heading: 0.175917
      heading-30@1.0:iae_heading: 0.319712
      heading-30@1.0:overshoot_heading: 0.175917
      heading+10@0.5:iae_heading: 0.125451
      heading+10@0.5:overshoot_heading: 0.16
      heading-60@1.5:iae_heading: 0.562127
      heading-60@1.5:overshoot_heading: 0.177721
      speed0-1.5:iae_speed: 0.336175
      speed0-1.5:overshoot_speed: 0.104986
      speed0-0.5:iae_speed: 0.12144
      speed0-0.5:overshoot_speed: 0.12947
      speed1.0-2.0:iae_speed: 0.200167
      speed1.0-2.0:overshoot_speed: 0.0892667
      speed1.5-0.5:iae_speed: 0.223336
      speed1.5-0.5:overshoot_speed: 0.120875
      leader:iae_heading: 0.0280649
      follower:iae_heading: 0.417488
      follower:iae_speed: 0.241773
      effort_heading: 1475.86
      effort_speed: 723.333
  deltas: compensation
  schedule:
    width_heading: 0.3
    width_speed: 0.2
    candidates:
    - heading: 'off'
      speed: 'off'
      no_worse: true
      mean_iae_ratio: 1.0
      worst_iae_ratio: 1.0
    - heading: 'off'
      speed: 0.0
      no_worse: false
      mean_iae_ratio: 0.858699
      worst_iae_ratio: 1.43158
    - heading: 'off'
      speed: 0.05
      no_worse: false
      mean_iae_ratio: 0.881698
      worst_iae_ratio: 1.23665
    - heading: 'off'
      speed: 0.1
      no_worse: false
      mean_iae_ratio: 0.902096
      worst_iae_ratio: 1.1108
    - heading: 'off'
      speed: 0.15
      no_worse: false
      mean_iae_ratio: 0.919616
      worst_iae_ratio: 1.05132
    - heading: 'off'
      speed: 0.2
      no_worse: true
      mean_iae_ratio: 0.93446
      worst_iae_ratio: 1.02625
    - heading: 0.1
      speed: 'off'
      no_worse: false
      mean_iae_ratio: 0.97833
      worst_iae_ratio: 1.11003
    - heading: 0.1
      speed: 0.0
      no_worse: false
      mean_iae_ratio: 0.837164
      worst_iae_ratio: 1.43158
    - heading: 0.1
      speed: 0.05
      no_worse: false
      mean_iae_ratio: 0.860119
      worst_iae_ratio: 1.23665
    - heading: 0.1
      speed: 0.1
      no_worse: false
      mean_iae_ratio: 0.880506
      worst_iae_ratio: 1.1108
    - heading: 0.1
      speed: 0.15
      no_worse: false
      mean_iae_ratio: 0.898006
      worst_iae_ratio: 1.11017
    - heading: 0.1
      speed: 0.2
      no_worse: false
      mean_iae_ratio: 0.912836
      worst_iae_ratio: 1.11012
    - heading: 0.2
      speed: 'off'
      no_worse: false
      mean_iae_ratio: 0.987001
      worst_iae_ratio: 1.05249
    - heading: 0.2
      speed: 0.0
      no_worse: false
      mean_iae_ratio: 0.845816
      worst_iae_ratio: 1.43158
    - heading: 0.2
      speed: 0.05
      no_worse: false
      mean_iae_ratio: 0.86879
      worst_iae_ratio: 1.23665
    - heading: 0.2
      speed: 0.1
      no_worse: false
      mean_iae_ratio: 0.889171
      worst_iae_ratio: 1.1108
    - heading: 0.2
      speed: 0.15
      no_worse: false
      mean_iae_ratio: 0.906672
      worst_iae_ratio: 1.05261
    - heading: 0.2
      speed: 0.2
      no_worse: false
      mean_iae_ratio: 0.921503
      worst_iae_ratio: 1.05256
    - heading: 0.3
      speed: 'off'
      no_worse: true
      mean_iae_ratio: 0.991827
      worst_iae_ratio: 1.02103
    - heading: 0.3
      speed: 0.0
      no_worse: false
      mean_iae_ratio: 0.850604
      worst_iae_ratio: 1.43158
    - heading: 0.3
      speed: 0.05
      no_worse: false
      mean_iae_ratio: 0.873589
      worst_iae_ratio: 1.23665
    - heading: 0.3
      speed: 0.1
      no_worse: false
      mean_iae_ratio: 0.893974
      worst_iae_ratio: 1.1108
    - heading: 0.3
      speed: 0.15
      no_worse: false
      mean_iae_ratio: 0.911482
      worst_iae_ratio: 1.05132
    - heading: 0.3
      speed: 0.2
      no_worse: true
      mean_iae_ratio: 0.926317
      worst_iae_ratio: 1.02625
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
    - 1.0
    - 0.394646
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.904762
    - 0.374417
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.818182
    - 0.355646
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.73913
    - 0.338043
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.666667
    - 0.321343
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.6
    - 0.305294
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.538462
    - 0.289654
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.481481
    - 0.274177
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.428571
    - 0.258614
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.37931
    - 0.242711
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.333333
    - 0.226209
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.290323
    - 0.208852
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.25
    - 0.190399
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.212121
    - 0.170644
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.176471
    - 0.149447
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.142857
    - 0.126766
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.111111
    - 0.102693
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0810811
    - 0.0774827
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0526316
    - 0.0515618
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.025641
    - 0.0255083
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
    - -0.0243339
    - -0.024264
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.047183
    - -0.0466512
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.0683494
    - -0.0666711
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.0876853
    - -0.0840213
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.105098
    - -0.0985955
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.120552
    - -0.110461
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.134064
    - -0.119814
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.145696
    - -0.126932
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.155547
    - -0.132131
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.163743
    - -0.135725
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.170427
    - -0.138012
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.175752
    - -0.139254
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.179871
    - -0.139675
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.182933
    - -0.139463
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.18508
    - -0.13877
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.186442
    - -0.137718
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.187137
    - -0.136403
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.187272
    - -0.1349
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.18694
    - -0.133267
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.186222
    - -0.131549
