# A long single line: 51 UUCVs abreast, the paper's controller, rules and heading, to study how
# the spacing error grows down a chain 25 links deep on each side of the middle leader
# (summary.json: spacing_error_rms_by_depth_ft, link_spacing_error_rms_ft; chain_error.png).
# Schema: README.md here.
name: line-51
seed: 1                     # terrain and friction seeds are spawned from it (`--seed N`)
duration_s: 240.0           # T; `--duration S` overrides it
dt_s: 0.01                  # control and dynamics step
output_period_s: 1.0        # one trajectories.csv row per vehicle per guidance step

field:
  size_ft: [500.0, 1700.0]  # X, Y: the line is 1,200 ft wide at the start, 1,350 ft at 27 ft
  z_range_ft: [0.0, 30.0]   # the terrain is rescaled to span exactly this range
  terrain:
    knot_spacing_ft: 100.0  # coarse knots: slopes of a few tens of degrees at most
  friction:
    bounds: [0.5, 1.5]      # multiplier of the nominal friction coefficients
    knot_spacing_ft: 50.0

vehicle:                    # section 4 (docs/paper.md#vehicle-parameters); world derives the rest
  weight_lb: 100.0
  length_ft: 2.3
  width_ft: 2.0
  height_ft: 1.0

controller:
  gains: gains/paper.yaml
  annfl: rules/annfl_paper.fz

formation:
  count: 51
  leader: 25                # the middle vehicle leads: chains 25 links deep on each side
  topology: chain           # leader -> neighbours -> outmost, on both sides
  initial_spacing_ft: 24.0
  desired_spacing_ft: 27.0
  start: {x_ft: 50.0, y_ft: 830.0, heading_rad: 0.0}
  v_nom_ft_s: 1.5
  v_max_ft_s: 2.0
  v_min_ft_s: 0.5
  guidance_period_s: 1.0
  rules: rules/formation_heading.fz
  dy_scale_ft: 9.0          # dY = 1 at 9 ft = 6 V_nom dt_g (the default 3 V_nom dt_g = 4.5 ft gives
                            # a 0.5 ft limit cycle on the real dynamics;
                            # docs/paper.md#decentralized-mode-choices)
  along_track_trim:         # extension, not in the paper
    enabled: false
    gain_per_s: 0.2

leader_heading:             # theta(t) = sum C_i t^i, rad, t in s (C0 first)
  coefficients_rad: [0.0, 0.0, 4.92560e-4, -9.32321e-6, 6.21961e-8, -1.79360e-10, 1.93572e-13]
