# The paper's scenario (paper.yaml) over an acoustic link: the followers hear their leaders
# through modems of a few hundred bit/s taking turns, late by the modem's processing and the
# sound's travel, and lose some messages, more with range.  Where the figures come from and
# what they do to the formation: docs/comms.md.  Schema: README.md here.
name: paper-acoustic
seed: 1
duration_s: 240.0
dt_s: 0.01
output_period_s: 1.0

field:
  size_ft: [500.0, 300.0]
  z_range_ft: [0.0, 30.0]
  terrain:
    knot_spacing_ft: 100.0
  friction:
    bounds: [0.5, 1.5]
    knot_spacing_ft: 50.0

vehicle:
  weight_lb: 100.0
  length_ft: 2.3
  width_ft: 2.0
  height_ft: 1.0

controller:
  gains: gains/paper.yaml
  annfl: rules/annfl_paper.fz

formation:
  count: 5
  leader: 2
  topology: chain
  initial_spacing_ft: 24.0
  desired_spacing_ft: 27.0
  start: {x_ft: 50.0, y_ft: 150.0, heading_rad: 0.0}
  v_nom_ft_s: 1.5
  v_max_ft_s: 2.0
  v_min_ft_s: 0.5
  guidance_period_s: 1.0
  rules: rules/formation_heading.fz
  dy_scale_ft: 9.0
  along_track_trim:
    enabled: false
    gain_per_s: 0.2

leader_heading:
  coefficients_rad: [0.0, 0.0, 4.92560e-4, -9.32321e-6, 6.21961e-8, -1.79360e-10, 1.93572e-13]

comms:
  update_period_s: 5.0        # each vehicle broadcasts once per TDMA cycle (5 slots of 1 s)
  latency_s: 0.5              # the modem's detection and decoding of a packet
  sound_speed_ft_s: 4900.0    # ~1,500 m/s; range / sound speed is added to the delay
  loss: 0.1                   # any message, whatever the range
  loss_by_range: [[0.0, 0.0], [300.0, 0.1], [600.0, 0.4]]   # ft, probability; more with range
  bandwidth:                  # TDMA: the group's vehicles take turns
    bit_rate_bps: 300.0       # a low-rate acoustic modem
    message_bits: 256         # one 32-byte frame: X, Y, yaw, speed, id, time, checksum
    guard_s: 0.12             # the sound's travel across the field (583 ft / 4,900 ft/s)
  predictor: dead_reckoning   # the leader moved on since: along its received yaw at its speed
  silence:                    # no fresh leader data for 20 s: hold the course, slowly
    after_s: 20.0
    behaviour: slow
    speed_ft_s: 0.5
