# Estimate error vs true distance: bias (signed along the line of sight) and standard deviation
# per 0.5 m bin, over repeated colliding flights.
experiment:
  name: error_vs_distance
  kind: error_vs_distance
  scenario: error_vs_distance.scenario.yaml
  trials: 24
  first_seed: 2001
  start_offset_sigma_m: [0.1, 0.1, 0.05]
  speed_sigma_mps: 0.05
  stop_after_pass_s: 1.0
scoring:
  error_bins: {min_distance_m: 0.0, bin_width_m: 0.5, bin_count: 20}
