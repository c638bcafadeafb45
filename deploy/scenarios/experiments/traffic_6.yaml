# Random traffic in a box (issue 15's suite): six drones, each trial drawing every drone's start
# anywhere in an 8 x 8 x 0.8 m box (at least 2.5 m from every other start), a straight course
# towards a goal in the box at least 5 m away, and a cruise speed in [0.5, 1.0] m/s, holding its
# start altitude; the camera looks along the course. Encounters come at every angle, height
# offset and closing speed, several at once. Plain ORCA and the paper's forward camera here;
# the sensing and the passing rule of the suite's grid: --sensing and --passing-rule.
# Run: orcamesh_experiments deploy/scenarios/experiments/traffic_6.yaml --out results
experiment:
  name: traffic_6
  kind: head_on
  scenario: traffic_6.scenario.yaml
  trials: 108
  first_seed: 1
  stop_after_pass_s: 1.5
traffic:
  box_min_m: [-4, -4, 1.6]
  box_max_m: [4, 4, 2.4]
  min_start_separation_m: 2.5
  min_path_m: 5.0
  speed_mps: [0.5, 1.0]
scoring:
  outcome: {min_measured_estimates: 3, u_active_mps: 0.05, min_cosine: 0.0,
            min_dance_duration_s: 0.2, max_hold_s: 0.15, test: full_dot}
  error_bins: {min_distance_m: 0.0, bin_width_m: 0.5, bin_count: 16}
