# Swarm scale: 2000 groups of the paper's five-vehicle line (10,000 vehicles), every group
# with its own central-board state (it switches to decentralized on its own) and the
# paper's heading polynomial; the field is sized for the grid of groups.  Schema: README.md.
name: swarm-10000
seed: 1                     # terrain and friction seeds are spawned from it (`--seed N`)
duration_s: 240.0
dt_s: 0.01                  # control and dynamics step
output_period_s: 1.0        # one trajectories.csv row per vehicle per guidance step
kernel: numba               # compiled steps: 2.3x real time here against numpy's 0.83x
                            # (docs/benchmarks.md); `--kernel numpy` runs the reference

field:
  size_ft: [2060.0, 7718.0]  # X, Y: sized for the grid of groups and 240 s of travel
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
  count: 5
  leader: 2                 # the middle vehicle leads (vehicles indexed by increasing start Y)
  topology: chain           # leader -> neighbours -> outmost, on both sides
  initial_spacing_ft: 24.0
  desired_spacing_ft: 27.0
  start: {x_ft: 50.0, y_ft: 100.0, heading_rad: 0.0}   # group 0's leader
  groups:                   # 2000 copies of the 5-vehicle line, 50 side by side along Y,
    count: 2000               # 40 rows along X; each group has its own board state
    across: 50
    pitch_y_ft: 150.0        # leader to leader along Y (a line is 108 ft wide at 27 ft)
    pitch_x_ft: 40.0         # row to row along X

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
