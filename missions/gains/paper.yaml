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
    width_heading: 0.25
    width_speed: 0.15
    ramp: 0.4
    candidates:
    - heading: 'off'
      speed: 'off'
      ramp: 0.3
      no_worse: true
      mean_iae_ratio: 1.0
      worst_iae_ratio: 1.0
      worst_case: no case worse than fixed
    - heading: 'off'
      speed: 0.05
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.892816
      worst_iae_ratio: 1.29498
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.1
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.905184
      worst_iae_ratio: 1.18134
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.15
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.919569
      worst_iae_ratio: 1.07148
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.2
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.935271
      worst_iae_ratio: 1.01882
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.25
      ramp: 0.3
      no_worse: true
      mean_iae_ratio: 0.952325
      worst_iae_ratio: 1.0
      worst_case: leader at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
    - heading: 0.1
      speed: 'off'
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.978298
      worst_iae_ratio: 1.11633
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.05
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.871265
      worst_iae_ratio: 1.29498
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.1
      speed: 0.1
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.8836
      worst_iae_ratio: 1.18134
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.1
      speed: 0.15
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.897942
      worst_iae_ratio: 1.11633
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.2
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.913609
      worst_iae_ratio: 1.11633
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.25
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.930638
      worst_iae_ratio: 1.11633
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 'off'
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.983039
      worst_iae_ratio: 1.06542
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 0.05
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.876009
      worst_iae_ratio: 1.29498
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.15
      speed: 0.1
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.888355
      worst_iae_ratio: 1.18134
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.15
      speed: 0.15
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.902693
      worst_iae_ratio: 1.0715
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.15
      speed: 0.2
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.918344
      worst_iae_ratio: 1.06542
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 0.25
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.935372
      worst_iae_ratio: 1.06542
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.2
      speed: 'off'
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.987781
      worst_iae_ratio: 1.03455
      worst_case: follower at friction 1.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 36 deg
    - heading: 0.2
      speed: 0.05
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.880771
      worst_iae_ratio: 1.29498
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.2
      speed: 0.1
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.89312
      worst_iae_ratio: 1.18134
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.2
      speed: 0.15
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.907464
      worst_iae_ratio: 1.07148
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.2
      speed: 0.2
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.923117
      worst_iae_ratio: 1.02068
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.2
      speed: 0.25
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.940138
      worst_iae_ratio: 1.02068
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.25
      speed: 'off'
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.992581
      worst_iae_ratio: 1.02142
      worst_case: follower at friction 1.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 36 deg
    - heading: 0.25
      speed: 0.05
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.88556
      worst_iae_ratio: 1.29498
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.1
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.897919
      worst_iae_ratio: 1.18134
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.15
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.912284
      worst_iae_ratio: 1.07148
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.2
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.927956
      worst_iae_ratio: 1.01882
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.25
      ramp: 0.3
      no_worse: true
      mean_iae_ratio: 0.944977
      worst_iae_ratio: 1.00033
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.3
      speed: 'off'
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.996434
      worst_iae_ratio: 1.00894
      worst_case: follower at friction 1.5, nominal, slope 18 deg
    - heading: 0.3
      speed: 0.05
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.889384
      worst_iae_ratio: 1.29498
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.1
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.901746
      worst_iae_ratio: 1.18134
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.15
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.91612
      worst_iae_ratio: 1.07148
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.2
      ramp: 0.3
      no_worse: false
      mean_iae_ratio: 0.931808
      worst_iae_ratio: 1.01882
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.25
      ramp: 0.3
      no_worse: true
      mean_iae_ratio: 0.948834
      worst_iae_ratio: 1.0
      worst_case: leader at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
    - heading: 'off'
      speed: 0.05
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.904446
      worst_iae_ratio: 1.11548
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.1
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.918506
      worst_iae_ratio: 1.04126
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.15
      ramp: 0.4
      no_worse: true
      mean_iae_ratio: 0.933806
      worst_iae_ratio: 1.00042
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.2
      ramp: 0.4
      no_worse: true
      mean_iae_ratio: 0.950547
      worst_iae_ratio: 1.0
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
    - heading: 'off'
      speed: 0.25
      ramp: 0.4
      no_worse: true
      mean_iae_ratio: 0.967877
      worst_iae_ratio: 1.0
      worst_case: leader at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
    - heading: 0.1
      speed: 'off'
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.983054
      worst_iae_ratio: 1.0672
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.05
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.887646
      worst_iae_ratio: 1.11548
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.1
      speed: 0.1
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.901671
      worst_iae_ratio: 1.0672
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.15
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.916932
      worst_iae_ratio: 1.0672
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.2
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.93364
      worst_iae_ratio: 1.0672
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.25
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.950949
      worst_iae_ratio: 1.0672
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 'off'
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.987654
      worst_iae_ratio: 1.03251
      worst_case: follower at friction 1.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 36 deg
    - heading: 0.15
      speed: 0.05
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.892244
      worst_iae_ratio: 1.11548
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.15
      speed: 0.1
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.906277
      worst_iae_ratio: 1.04127
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.15
      speed: 0.15
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.921548
      worst_iae_ratio: 1.02816
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 0.2
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.938257
      worst_iae_ratio: 1.02816
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 0.25
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.955559
      worst_iae_ratio: 1.02816
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.2
      speed: 'off'
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.992086
      worst_iae_ratio: 1.02141
      worst_case: follower at friction 1.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 36 deg
    - heading: 0.2
      speed: 0.05
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.896675
      worst_iae_ratio: 1.11548
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.2
      speed: 0.1
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.910718
      worst_iae_ratio: 1.04126
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.2
      speed: 0.15
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.925989
      worst_iae_ratio: 1.00198
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.2
      speed: 0.2
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.942699
      worst_iae_ratio: 1.00198
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.2
      speed: 0.25
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.959999
      worst_iae_ratio: 1.00198
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.25
      speed: 'off'
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.995687
      worst_iae_ratio: 1.01063
      worst_case: follower at friction 1.5, nominal, slope 18 deg
    - heading: 0.25
      speed: 0.05
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.900247
      worst_iae_ratio: 1.11548
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.1
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.914294
      worst_iae_ratio: 1.04126
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.15
      ramp: 0.4
      no_worse: true
      mean_iae_ratio: 0.929574
      worst_iae_ratio: 1.00042
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.2
      ramp: 0.4
      no_worse: true
      mean_iae_ratio: 0.946291
      worst_iae_ratio: 1.00015
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.25
      speed: 0.25
      ramp: 0.4
      no_worse: true
      mean_iae_ratio: 0.9636
      worst_iae_ratio: 1.00015
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.3
      speed: 'off'
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.998064
      worst_iae_ratio: 1.00258
      worst_case: follower at friction 1.5, nominal, slope 18 deg
    - heading: 0.3
      speed: 0.05
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.902586
      worst_iae_ratio: 1.11548
      worst_case: speed1.0-2.0 at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.1
      ramp: 0.4
      no_worse: false
      mean_iae_ratio: 0.91664
      worst_iae_ratio: 1.04126
      worst_case: speed1.0-2.0 at friction 1.5, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.15
      ramp: 0.4
      no_worse: true
      mean_iae_ratio: 0.931931
      worst_iae_ratio: 1.00042
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.2
      ramp: 0.4
      no_worse: true
      mean_iae_ratio: 0.948656
      worst_iae_ratio: 1.0
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
    - heading: 0.3
      speed: 0.25
      ramp: 0.4
      no_worse: true
      mean_iae_ratio: 0.965969
      worst_iae_ratio: 1.0
      worst_case: leader at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
    - heading: 'off'
      speed: 0.05
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.917544
      worst_iae_ratio: 1.01297
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.1
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.932559
      worst_iae_ratio: 1.00244
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.15
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.948851
      worst_iae_ratio: 1.00022
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 'off'
      speed: 0.2
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.964875
      worst_iae_ratio: 1.0
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
    - heading: 'off'
      speed: 0.25
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.979108
      worst_iae_ratio: 1.0
      worst_case: leader at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
    - heading: 0.1
      speed: 'off'
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.987392
      worst_iae_ratio: 1.03525
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.05
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.905044
      worst_iae_ratio: 1.03527
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.1
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.92003
      worst_iae_ratio: 1.03525
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.15
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.936297
      worst_iae_ratio: 1.03525
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.2
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.9523
      worst_iae_ratio: 1.03525
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.1
      speed: 0.25
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.966515
      worst_iae_ratio: 1.03525
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 'off'
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.991511
      worst_iae_ratio: 1.02136
      worst_case: follower at friction 1.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 36 deg
    - heading: 0.15
      speed: 0.05
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.909162
      worst_iae_ratio: 1.01297
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.15
      speed: 0.1
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.92415
      worst_iae_ratio: 1.00756
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 0.15
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.940416
      worst_iae_ratio: 1.00756
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 0.2
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.956419
      worst_iae_ratio: 1.00756
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.15
      speed: 0.25
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.970637
      worst_iae_ratio: 1.00756
      worst_case: heading-60@1.5 at friction 1.375, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.2
      speed: 'off'
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.99489
      worst_iae_ratio: 1.01149
      worst_case: follower at friction 1.5, nominal, slope 18 deg
    - heading: 0.2
      speed: 0.05
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.912527
      worst_iae_ratio: 1.01297
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.2
      speed: 0.1
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.92752
      worst_iae_ratio: 1.00244
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.2
      speed: 0.15
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.943789
      worst_iae_ratio: 1.00108
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.2
      speed: 0.2
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.959797
      worst_iae_ratio: 1.00108
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.2
      speed: 0.25
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.974015
      worst_iae_ratio: 1.00108
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.25
      speed: 'off'
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.99733
      worst_iae_ratio: 1.00477
      worst_case: follower at friction 1.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 36 deg
    - heading: 0.25
      speed: 0.05
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.914942
      worst_iae_ratio: 1.01297
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.1
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.929944
      worst_iae_ratio: 1.00244
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.15
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.94622
      worst_iae_ratio: 1.00022
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.25
      speed: 0.2
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.962231
      worst_iae_ratio: 1.00008
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.25
      speed: 0.25
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.976452
      worst_iae_ratio: 1.00008
      worst_case: heading-60@1.5 at friction 1.25, plant weight x1.07 drag x1.2 gauge x1.03, slope 36
        deg
    - heading: 0.3
      speed: 'off'
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.998837
      worst_iae_ratio: 1.00134
      worst_case: follower at friction 1.5, plant weight x1.07 drag x1.2 gauge x1.03, slope 0 deg
    - heading: 0.3
      speed: 0.05
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.916427
      worst_iae_ratio: 1.01297
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.1
      ramp: 0.5
      no_worse: false
      mean_iae_ratio: 0.931433
      worst_iae_ratio: 1.00244
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.15
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.947716
      worst_iae_ratio: 1.00022
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 36 deg
    - heading: 0.3
      speed: 0.2
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.963732
      worst_iae_ratio: 1.0
      worst_case: speed1.0-2.0 at friction 1.25, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
    - heading: 0.3
      speed: 0.25
      ramp: 0.5
      no_worse: true
      mean_iae_ratio: 0.977956
      worst_iae_ratio: 1.0
      worst_case: leader at friction 1.375, plant weight x0.93 drag x0.8 gauge x0.97, slope 18 deg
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
    - -0.491974
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.451835
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.403418
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.348497
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.289917
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.23099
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
    - -0.124809
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.0825623
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.0495017
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.0258789
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.010973
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.00321045
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - -0.000388193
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
    - 0.000388193
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.00321045
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.010973
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0258789
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.000610018
    - 0.0495017
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.00481567
    - 0.0825623
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0158499
    - 0.124809
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0362305
    - 0.175
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0675023
    - 0.23099
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.110083
    - 0.289917
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.163212
    - 0.348497
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.225
    - 0.403418
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.292587
    - 0.451835
  - - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.0
    - 0.362396
    - 0.491974
