# Controller gains written by `uucv tune --seed 0` (agents/tune.py). Do not edit. NOT CONVERGED (written with --accept-unconverged).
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
  converged: false
  failed_points:
  - 1.125
  - 1.5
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
  kp_heading: 219.332
  ki_heading: 120.808
  kd_heading: 22.8695
  kp_speed: 37.545
  ki_speed: 21.9014
  kd_speed: 0.15427
  ff_heading: 1.0
  ff_speed: 1.0
estimator:
  initial: 1.0
  forgetting: 0.995
  p0: 1.0
  min_speed: 0.05
  min_yaw_rate: 0.02
  surge_noise: 1.0
  yaw_noise: 1.0
  gauge_uncertainty: 0.05
  mass_p0: 0.01
  filter_tau: 0.2
  drag_p0: 0.1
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
      heading+30@1.0:iae_heading: 0.20464
      heading+30@1.0:overshoot_heading: 0.0715577
      heading-30@1.0:iae_heading: 0.20464
      heading-30@1.0:overshoot_heading: 0.0715577
      heading+10@0.5:iae_heading: 0.0843477
      heading+10@0.5:overshoot_heading: 0.0873623
      heading-60@1.5:iae_heading: 0.396981
      heading-60@1.5:overshoot_heading: 0.0618509
      speed0-1.5:iae_speed: 0.271101
      speed0-1.5:overshoot_speed: 0.0556792
      speed0-0.5:iae_speed: 0.0972059
      speed0-0.5:overshoot_speed: 0.0662486
      speed1.0-2.0:iae_speed: 0.160941
      speed1.0-2.0:overshoot_speed: 0.0476972
      speed1.5-0.5:iae_speed: 0.178184
      speed1.5-0.5:overshoot_speed: 0.0612914
      leader:iae_heading: 0.0256155
      follower:iae_heading: 0.280713
      follower:iae_speed: 0.173082
      effort_heading: 1683.82
      effort_speed: 823.945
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
  points:
  - friction: 0.5
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 11
    gamma: 0.112751
    used: optimum
    design_objectives:
      heading+30@1.0:iae_heading: 0.132349
      heading+30@1.0:overshoot_heading: 0.0462422
      heading-30@1.0:iae_heading: 0.132349
      heading-30@1.0:overshoot_heading: 0.0462422
      heading+10@0.5:iae_heading: 0.0470685
      heading+10@0.5:overshoot_heading: 0.055088
      heading-60@1.5:iae_heading: 0.270145
      heading-60@1.5:overshoot_heading: 0.0318741
      speed0-1.5:iae_speed: 0.203751
      speed0-1.5:overshoot_speed: 0.0335711
      speed0-0.5:iae_speed: 0.0718227
      speed0-0.5:overshoot_speed: 0.0382537
      speed1.0-2.0:iae_speed: 0.122327
      speed1.0-2.0:overshoot_speed: 0.0294094
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0358656
      leader:iae_heading: 0.0146798
      follower:iae_heading: 0.167926
      follower:iae_speed: 0.122997
      effort_heading: 2145.3
      effort_speed: 896.715
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.138129
      heading+30@1.0:overshoot_heading: 0.0510214
      heading-30@1.0:iae_heading: 0.138129
      heading-30@1.0:overshoot_heading: 0.0510214
      heading+10@0.5:iae_heading: 0.0470685
      heading+10@0.5:overshoot_heading: 0.0550748
      heading-60@1.5:iae_heading: 0.277511
      heading-60@1.5:overshoot_heading: 0.0353121
      speed0-1.5:iae_speed: 0.389992
      speed0-1.5:overshoot_speed: 0.0982091
      speed0-0.5:iae_speed: 0.267721
      speed0-0.5:overshoot_speed: 0.251927
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0146798
      follower:iae_heading: 0.169504
      follower:iae_speed: 0.123494
      effort_heading: 2115.62
      effort_speed: 898.764
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
    real_dynamics_iae_ratio: 0.834601
  - friction: 0.625
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 13
    gamma: 0.0796763
    used: optimum
    design_objectives:
      heading+30@1.0:iae_heading: 0.137453
      heading+30@1.0:overshoot_heading: 0.0461044
      heading-30@1.0:iae_heading: 0.137453
      heading-30@1.0:overshoot_heading: 0.0461044
      heading+10@0.5:iae_heading: 0.0499698
      heading+10@0.5:overshoot_heading: 0.0557212
      heading-60@1.5:iae_heading: 0.284651
      heading-60@1.5:overshoot_heading: 0.0352098
      speed0-1.5:iae_speed: 0.204399
      speed0-1.5:overshoot_speed: 0.0342835
      speed0-0.5:iae_speed: 0.0719821
      speed0-0.5:overshoot_speed: 0.0390164
      speed1.0-2.0:iae_speed: 0.121965
      speed1.0-2.0:overshoot_speed: 0.0298687
      speed1.5-0.5:iae_speed: 0.133181
      speed1.5-0.5:overshoot_speed: 0.0363765
      leader:iae_heading: 0.0166137
      follower:iae_heading: 0.178548
      follower:iae_speed: 0.123115
      effort_heading: 2081.53
      effort_speed: 902.113
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.142139
      heading+30@1.0:overshoot_heading: 0.0502188
      heading-30@1.0:iae_heading: 0.142139
      heading-30@1.0:overshoot_heading: 0.0502188
      heading+10@0.5:iae_heading: 0.0499698
      heading+10@0.5:overshoot_heading: 0.055718
      heading-60@1.5:iae_heading: 0.285207
      heading-60@1.5:overshoot_heading: 0.0353569
      speed0-1.5:iae_speed: 0.343415
      speed0-1.5:overshoot_speed: 0.0822167
      speed0-0.5:iae_speed: 0.217032
      speed0-0.5:overshoot_speed: 0.197964
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0166137
      follower:iae_heading: 0.178926
      follower:iae_speed: 0.123494
      effort_heading: 2078.95
      effort_speed: 908.246
    real_dynamics_scale:
      heading: 0.25
      speed: 0.0
    real_dynamics_iae_ratio: 0.81955
  - friction: 0.75
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 14
    gamma: 0.0567553
    used: optimum
    design_objectives:
      heading+30@1.0:iae_heading: 0.14226
      heading+30@1.0:overshoot_heading: 0.0450593
      heading-30@1.0:iae_heading: 0.14226
      heading-30@1.0:overshoot_heading: 0.0450593
      heading+10@0.5:iae_heading: 0.0536361
      heading+10@0.5:overshoot_heading: 0.0565475
      heading-60@1.5:iae_heading: 0.293289
      heading-60@1.5:overshoot_heading: 0.0348207
      speed0-1.5:iae_speed: 0.206249
      speed0-1.5:overshoot_speed: 0.0344393
      speed0-0.5:iae_speed: 0.072727
      speed0-0.5:overshoot_speed: 0.0392574
      speed1.0-2.0:iae_speed: 0.12242
      speed1.0-2.0:overshoot_speed: 0.029852
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363795
      leader:iae_heading: 0.0186352
      follower:iae_heading: 0.189111
      follower:iae_speed: 0.123486
      effort_heading: 2037.34
      effort_speed: 910.726
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.146474
      heading+30@1.0:overshoot_heading: 0.049394
      heading-30@1.0:iae_heading: 0.146474
      heading-30@1.0:overshoot_heading: 0.049394
      heading+10@0.5:iae_heading: 0.0536361
      heading+10@0.5:overshoot_heading: 0.0571764
      heading-60@1.5:iae_heading: 0.293289
      heading-60@1.5:overshoot_heading: 0.0353301
      speed0-1.5:iae_speed: 0.2974
      speed0-1.5:overshoot_speed: 0.0662737
      speed0-0.5:iae_speed: 0.167327
      speed0-0.5:overshoot_speed: 0.144361
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0186352
      follower:iae_heading: 0.189931
      follower:iae_speed: 0.123494
      effort_heading: 2035.38
      effort_speed: 914.702
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
    real_dynamics_iae_ratio: 0.783339
  - friction: 0.875
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 12
    gamma: 0.0282354
    used: optimum
    design_objectives:
      heading+30@1.0:iae_heading: 0.146982
      heading+30@1.0:overshoot_heading: 0.0450591
      heading-30@1.0:iae_heading: 0.146982
      heading-30@1.0:overshoot_heading: 0.0450591
      heading+10@0.5:iae_heading: 0.0583398
      heading+10@0.5:overshoot_heading: 0.0596512
      heading-60@1.5:iae_heading: 0.295189
      heading-60@1.5:overshoot_heading: 0.0322058
      speed0-1.5:iae_speed: 0.207156
      speed0-1.5:overshoot_speed: 0.0345706
      speed0-0.5:iae_speed: 0.0731375
      speed0-0.5:overshoot_speed: 0.0394518
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.029844
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363675
      leader:iae_heading: 0.0208419
      follower:iae_heading: 0.20284
      follower:iae_speed: 0.12348
      effort_heading: 1982.36
      effort_speed: 919.199
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.146982
      heading+30@1.0:overshoot_heading: 0.0450591
      heading-30@1.0:iae_heading: 0.146982
      heading-30@1.0:overshoot_heading: 0.0450591
      heading+10@0.5:iae_heading: 0.0583398
      heading+10@0.5:overshoot_heading: 0.0596512
      heading-60@1.5:iae_heading: 0.295189
      heading-60@1.5:overshoot_heading: 0.0322058
      speed0-1.5:iae_speed: 0.252096
      speed0-1.5:overshoot_speed: 0.0504168
      speed0-0.5:iae_speed: 0.119093
      speed0-0.5:overshoot_speed: 0.0913964
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0208419
      follower:iae_heading: 0.20284
      follower:iae_speed: 0.123494
      effort_heading: 1982.36
      effort_speed: 921.41
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
    real_dynamics_iae_ratio: 0.736613
  - friction: 1.0
    success: true
    status: 0
    message: 'nominal point: zero deltas by construction'
    iterations: 0
    gamma: 0.0
    used: nominal
    design_objectives:
      heading+30@1.0:iae_heading: 0.151923
      heading+30@1.0:overshoot_heading: 0.0445175
      heading-30@1.0:iae_heading: 0.151923
      heading-30@1.0:overshoot_heading: 0.0445175
      heading+10@0.5:iae_heading: 0.064432
      heading+10@0.5:overshoot_heading: 0.0634474
      heading-60@1.5:iae_heading: 0.304276
      heading-60@1.5:overshoot_heading: 0.0321424
      speed0-1.5:iae_speed: 0.207935
      speed0-1.5:overshoot_speed: 0.0347101
      speed0-0.5:iae_speed: 0.073529
      speed0-0.5:overshoot_speed: 0.0396724
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0231924
      follower:iae_heading: 0.217708
      follower:iae_speed: 0.123494
      effort_heading: 1927.92
      effort_speed: 930.696
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.151923
      heading+30@1.0:overshoot_heading: 0.0445175
      heading-30@1.0:iae_heading: 0.151923
      heading-30@1.0:overshoot_heading: 0.0445175
      heading+10@0.5:iae_heading: 0.064432
      heading+10@0.5:overshoot_heading: 0.0634474
      heading-60@1.5:iae_heading: 0.304276
      heading-60@1.5:overshoot_heading: 0.0321424
      speed0-1.5:iae_speed: 0.207935
      speed0-1.5:overshoot_speed: 0.0347101
      speed0-0.5:iae_speed: 0.073529
      speed0-0.5:overshoot_speed: 0.0396724
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0231924
      follower:iae_heading: 0.217708
      follower:iae_speed: 0.123494
      effort_heading: 1927.92
      effort_speed: 930.696
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
    real_dynamics_iae_ratio: 0.999782
  - friction: 1.125
    success: false
    status: 9
    message: Iteration limit reached
    iterations: 60
    gamma: 0.0195604
    used: fallback_zero
    design_objectives:
      heading+30@1.0:iae_heading: 0.153993
      heading+30@1.0:overshoot_heading: 0.0448697
      heading-30@1.0:iae_heading: 0.153993
      heading-30@1.0:overshoot_heading: 0.0448697
      heading+10@0.5:iae_heading: 0.0659443
      heading+10@0.5:overshoot_heading: 0.0646223
      heading-60@1.5:iae_heading: 0.304035
      heading-60@1.5:overshoot_heading: 0.0301725
      speed0-1.5:iae_speed: 0.20861
      speed0-1.5:overshoot_speed: 0.034815
      speed0-0.5:iae_speed: 0.0738992
      speed0-0.5:overshoot_speed: 0.0398593
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0235474
      follower:iae_heading: 0.220669
      follower:iae_speed: 0.123494
      effort_heading: 1963.5
      effort_speed: 942.584
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.157296
      heading+30@1.0:overshoot_heading: 0.0441577
      heading-30@1.0:iae_heading: 0.157296
      heading-30@1.0:overshoot_heading: 0.0441577
      heading+10@0.5:iae_heading: 0.0724877
      heading+10@0.5:overshoot_heading: 0.0691099
      heading-60@1.5:iae_heading: 0.31383
      heading-60@1.5:overshoot_heading: 0.0320191
      speed0-1.5:iae_speed: 0.165582
      speed0-1.5:overshoot_speed: 0.0192558
      speed0-0.5:iae_speed: 0.0517566
      speed0-0.5:overshoot_speed: 0.0
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0257442
      follower:iae_heading: 0.235471
      follower:iae_speed: 0.123494
      effort_heading: 1872.98
      effort_speed: 938.573
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
    real_dynamics_iae_ratio: 0.815088
  - friction: 1.25
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 28
    gamma: 0.0405766
    used: optimum
    design_objectives:
      heading+30@1.0:iae_heading: 0.154138
      heading+30@1.0:overshoot_heading: 0.0401221
      heading-30@1.0:iae_heading: 0.154138
      heading-30@1.0:overshoot_heading: 0.0401221
      heading+10@0.5:iae_heading: 0.0670465
      heading+10@0.5:overshoot_heading: 0.0617436
      heading-60@1.5:iae_heading: 0.314255
      heading-60@1.5:overshoot_heading: 0.0294243
      speed0-1.5:iae_speed: 0.123453
      speed0-1.5:overshoot_speed: 0.00298054
      speed0-0.5:iae_speed: 0.0765125
      speed0-0.5:overshoot_speed: 0.0
      speed1.0-2.0:iae_speed: 0.103149
      speed1.0-2.0:overshoot_speed: 0.0117508
      speed1.5-0.5:iae_speed: 0.115738
      speed1.5-0.5:overshoot_speed: 0.0144203
      leader:iae_heading: 0.0241334
      follower:iae_heading: 0.220437
      follower:iae_speed: 0.102236
      effort_heading: 2006.15
      effort_speed: 968.46
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.16311
      heading+30@1.0:overshoot_heading: 0.0441611
      heading-30@1.0:iae_heading: 0.16311
      heading-30@1.0:overshoot_heading: 0.0441611
      heading+10@0.5:iae_heading: 0.0834531
      heading+10@0.5:overshoot_heading: 0.0775697
      heading-60@1.5:iae_heading: 0.317073
      heading-60@1.5:overshoot_heading: 0.0293187
      speed0-1.5:iae_speed: 0.126889
      speed0-1.5:overshoot_speed: 0.00433489
      speed0-0.5:iae_speed: 0.107037
      speed0-0.5:overshoot_speed: 0.0
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0285756
      follower:iae_heading: 0.259545
      follower:iae_speed: 0.123494
      effort_heading: 1817.19
      effort_speed: 942.99
    real_dynamics_scale:
      heading: 0.0
      speed: 0.0
    real_dynamics_iae_ratio: 0.840587
  - friction: 1.375
    success: true
    status: 0
    message: Optimization terminated successfully
    iterations: 58
    gamma: 0.0793428
    used: optimum
    design_objectives:
      heading+30@1.0:iae_heading: 0.161805
      heading+30@1.0:overshoot_heading: 0.0422034
      heading-30@1.0:iae_heading: 0.161805
      heading-30@1.0:overshoot_heading: 0.0422034
      heading+10@0.5:iae_heading: 0.0663984
      heading+10@0.5:overshoot_heading: 0.0587053
      heading-60@1.5:iae_heading: 0.323638
      heading-60@1.5:overshoot_heading: 0.0295145
      speed0-1.5:iae_speed: 0.116119
      speed0-1.5:overshoot_speed: 0.0
      speed0-0.5:iae_speed: 0.079363
      speed0-0.5:overshoot_speed: 0.0
      speed1.0-2.0:iae_speed: 0.0701955
      speed1.0-2.0:overshoot_speed: 0.00354893
      speed1.5-0.5:iae_speed: 0.0780417
      speed1.5-0.5:overshoot_speed: 0.00429656
      leader:iae_heading: 0.0250325
      follower:iae_heading: 0.218895
      follower:iae_speed: 0.0807712
      effort_heading: 2080.89
      effort_speed: 1004.54
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.170054
      heading+30@1.0:overshoot_heading: 0.0448163
      heading-30@1.0:iae_heading: 0.170054
      heading-30@1.0:overshoot_heading: 0.0448163
      heading+10@0.5:iae_heading: 0.0988513
      heading+10@0.5:overshoot_heading: 0.0904058
      heading-60@1.5:iae_heading: 0.327559
      heading-60@1.5:overshoot_heading: 0.0294053
      speed0-1.5:iae_speed: 0.154502
      speed0-1.5:overshoot_speed: 0.0
      speed0-0.5:iae_speed: 0.162322
      speed0-0.5:overshoot_speed: 0.0
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.0316493
      follower:iae_heading: 0.287519
      follower:iae_speed: 0.123494
      effort_heading: 1768.83
      effort_speed: 953.429
    real_dynamics_scale:
      heading: 0.0
      speed: 1.0
    real_dynamics_iae_ratio: 0.719842
  - friction: 1.5
    success: false
    status: 9
    message: Iteration limit reached
    iterations: 60
    gamma: 0.15294
    used: last_iterate
    design_objectives:
      heading+30@1.0:iae_heading: 0.155115
      heading+30@1.0:overshoot_heading: 0.0428922
      heading-30@1.0:iae_heading: 0.155115
      heading-30@1.0:overshoot_heading: 0.0428922
      heading+10@0.5:iae_heading: 0.065236
      heading+10@0.5:overshoot_heading: 0.0609886
      heading-60@1.5:iae_heading: 0.30978
      heading-60@1.5:overshoot_heading: 0.0279563
      speed0-1.5:iae_speed: 0.116238
      speed0-1.5:overshoot_speed: 0.0
      speed0-0.5:iae_speed: 0.0847745
      speed0-0.5:overshoot_speed: 0.0
      speed1.0-2.0:iae_speed: 0.0548722
      speed1.0-2.0:overshoot_speed: 0.00248215
      speed1.5-0.5:iae_speed: 0.0599235
      speed1.5-0.5:overshoot_speed: 0.00290771
      leader:iae_heading: 0.0267394
      follower:iae_heading: 0.216419
      follower:iae_speed: 0.0680121
      effort_heading: 2169.16
      effort_speed: 1073.04
    design_objectives_fixed:
      heading+30@1.0:iae_heading: 0.179138
      heading+30@1.0:overshoot_heading: 0.0464511
      heading-30@1.0:iae_heading: 0.179138
      heading-30@1.0:overshoot_heading: 0.0464511
      heading+10@0.5:iae_heading: 0.121946
      heading+10@0.5:overshoot_heading: 0.11123
      heading-60@1.5:iae_heading: 0.331003
      heading-60@1.5:overshoot_heading: 0.0277469
      speed0-1.5:iae_speed: 0.209068
      speed0-1.5:overshoot_speed: 0.0
      speed0-0.5:iae_speed: 0.217612
      speed0-0.5:overshoot_speed: 0.0
      speed1.0-2.0:iae_speed: 0.122422
      speed1.0-2.0:overshoot_speed: 0.0298597
      speed1.5-0.5:iae_speed: 0.133732
      speed1.5-0.5:overshoot_speed: 0.0363888
      leader:iae_heading: 0.035041
      follower:iae_heading: 0.314883
      follower:iae_speed: 0.123494
      effort_heading: 1706.67
      effort_speed: 961.771
    real_dynamics_scale:
      heading: 0.0
      speed: 1.0
    real_dynamics_iae_ratio: 0.687198
  reset_by_final_check:
  - 1.375
  sqp_delta_table:
  - - 65.5469
    - 35.5931
    - 7.04506
    - -0.112152
    - -0.439414
    - -0.0106735
    - 0.5
    - -8.65411e-11
  - - 13.4213
    - 7.26545
    - 1.35831
    - 0.136472
    - 0.154034
    - -0.00284261
    - 0.5
    - -8.26337e-05
  - - 2.27098
    - -0.874347
    - 0.27759
    - -9.00964e-05
    - -0.00654164
    - -1.26898e-05
    - 0.3293
    - -6.37146e-12
  - - 6.2338e-12
    - 4.80163e-12
    - 6.75382e-13
    - 0.0139413
    - -0.00521806
    - 0.00129114
    - 0.142857
    - -5.01821e-14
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
    - 0.0
    - 0.0
  - - -6.71028
    - -15.4165
    - 0.297056
    - 1.28107
    - -13.5734
    - -0.0180288
    - 0.0736299
    - -0.0645826
  - - -49.2661
    - -40.9912
    - -3.89676
    - 6.10074
    - -18.9374
    - -0.0924264
    - 0.330809
    - -0.0390203
  - - -86.6526
    - -47.4747
    - -11.2289
    - 16.2229
    - -18.9374
    - -0.104848
    - 0.421365
    - -0.0482638
  delta_table:
  - - 0.0
    - 0.0
    - -4.57391
    - 7.509
    - 0.0
    - 0.0
    - 1.0
    - 0.6
  - - 3.35532
    - 1.81636
    - -4.23433
    - 15.018
    - 0.0
    - 0.0
    - 0.575
    - 0.4
  - - 43.8664
    - 0.0
    - 0.0
    - 15.018
    - 0.0
    - 0.0
    - 0.333333
    - 0.133333
  - - 43.8664
    - 0.0
    - 0.0
    - 15.018
    - 0.0
    - 0.0
    - 0.142857
    - -0.0571429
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
    - -4.57391
    - 22.527
    - 0.0
    - 0.0
    - -0.111111
    - -0.111111
  - - 0.0
    - 0.0
    - -4.57391
    - 22.527
    - 0.0
    - 0.0
    - -0.2
    - -0.2
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.272727
    - -0.272727
  - - 0.0
    - 0.0
    - 0.0
    - 46.2589
    - -18.9374
    - -0.104848
    - -0.333333
    - -0.0482638
