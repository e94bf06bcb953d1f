# What `uucv tune` designs the PID + ANNFL controller for (agents/tune_spec.py reads this file).
# The design family: every scenario below runs at every grid multiplier, in the SQP's design
# model on flat ground and on the real dynamics on every verify slope.  The validation suite
# (benchmarks/bench_controller.py) uses other steps, speeds, ramps, frictions and plants that
# are NOT in this file.  Headings in degrees, speeds in ft/s, times in s.
format: uucv-tune-spec/1
# The fixed PID: goal attainment at s = 1 over the family with every step's overshoot held to
# overshoot_limit (a fraction of the step); no compass refinement on the real dynamics
# (refine_rounds: 0; it raised the speed gain to 220 lb s/ft, which amplifies sensor noise).
# The integrators fast enough to settle a friction other than nominal within 6 s: ki / kp at
# least settle_rate_* (1/s; docs/controller.md: a 5 lb rolling-resistance error, s = 0.5 or
# 1.5, leaves 5 lb / (kp_speed + drag slope), about 0.13 ft/s at kp 33, to remove to 0.005 ft/s
# in 6 s: ki / kp > 0.64 /s; a turn's parking error against static friction is wound through at
# the heading loop's rate: 0.2 /s left 0.27-0.35 deg after 6 s, 0.5 /s 0.02-0.03 deg).  The
# controller's approach hold (integral_approach_rate) keeps these rates from overshooting.
overshoot_limit: 0.01
refine_rounds: 0
settle_rate_speed: 0.8
settle_rate_heading: 0.5
# ... and each proportional gain at least the one that keeps the steady error of the largest
# friction error within the bounds (s = 0.5 or 1.5, uncompensated) inside the integral
# separation band (agents.tune.separation_floors: 33.3 lb s/ft, 288 lb ft/rad): with a smaller
# gain that error stays outside the band and is never integrated away (a design without this
# floor chose kp_speed 15.8, which left 0.29 ft/s at s = 1.5).
separation_margin: 1.0
# SLSQP iterations of each goal-attainment pass (the settling rates make the fixed design's
# problem take more than the default 60)
maxiter: 150
# The delta-gains: the compensation schedule (agents/schedule.py) with no dead zone: the
# estimate is compensated in full (the estimate is the posterior mean, the data weighed against
# the prior; a dead zone hid friction errors of 45 %), in the heading loop above nominal only
# (heading_sides: 1; below nominal the fixed controller's over-compensation acts as a relay
# that speeds up small turns: compensating the estimate there lost up to 1.46 times the fixed
# IAE on a 10 deg step at s = 0.55, docs/controller.md).  "off" (the fixed controller's
# compensation in a loop) is always a candidate too.
deltas: compensation
deadzone_heading: [0.0]
deadzone_speed: [0.0]
deadzone_ramp: [0.0]
heading_sides: 1
annfl_terms: 41
# ... no worse than fixed also on these plants (the vehicle's weight, hull drag and track gauge
# scaled; the controller keeps its nominal model), with white noise on the measured u and r.
# Not the validation's plants (benchmarks/bench_controller.py: +-10 %, +-30 %, +-5 %).
robust_plants:
  - {weight: 1.07, drag: 1.2, gauge: 1.03}
  - {weight: 0.93, drag: 0.8, gauge: 0.97}
robust_noise: [0.02, 0.01, 77]
# A candidate counts as no worse than fixed if each IAE is within 0.1 % (+ 3e-5) of the fixed
# one's on every case (the estimator's start-up inside the dead zone; agents/schedule.py).
select_tolerance: 0.001
grid: [0.5, 0.625, 0.75, 0.875, 1.0, 1.125, 1.25, 1.375, 1.5]
verify_slopes_deg: [0.0, 18.0, 36.0]
scenarios:
  # heading steps of several sizes and both signs, at several cruise speeds
  - {name: heading+30@1.0, heading_step_deg: 30, speed_from: 1.0}
  - {name: heading-30@1.0, heading_step_deg: -30, speed_from: 1.0}
  - {name: heading+10@0.5, heading_step_deg: 10, speed_from: 0.5}
  - {name: heading-60@1.5, heading_step_deg: -60, speed_from: 1.5}
  # speed steps from and to several speeds
  - {name: speed0-1.5, speed_from: 0.0, speed_to: 1.5}
  - {name: speed0-0.5, speed_from: 0.0, speed_to: 0.5}
  - {name: speed1.0-2.0, speed_from: 1.0, speed_to: 2.0}
  - {name: speed1.5-0.5, speed_from: 1.5, speed_to: 0.5}
  # the formation's own command profiles (1 s guidance period)
  - {name: leader, kind: leader, speed_from: 1.5, t0_s: 20}
  - {name: follower, kind: follower, heading_step_deg: 15, speed_from: 1.0, speed_to: 2.0, seed: 7}
# `uucv tune --quick`: a subset for the test suite and a first look
quick:
  grid: [0.5, 1.0, 1.5]
  verify_slopes_deg: [0.0]
  scenarios: [heading+30@1.0, speed0-1.5, speed0-0.5, follower]
  maxiter: 15
  n_starts: 1
  verify_scales: [1.0, 0.5]
  refine_rounds: 1
