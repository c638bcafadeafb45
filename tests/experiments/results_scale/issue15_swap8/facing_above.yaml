experiment:
  name: facing_above
  kind: head_on
  scenario: facing_above.scenario.yaml
  trials: 10
  first_seed: 1
  start_offset_sigma_m: [0.05, 0.05, 0.02]
  speed_sigma_mps: 0.02
scoring:
  outcome: {min_measured_estimates: 3, u_active_mps: 0.05, min_cosine: 0.0,
            min_dance_duration_s: 0.2, max_hold_s: 0.15, test: full_dot}
  error_bins: {min_distance_m: 0.0, bin_width_m: 0.5, bin_count: 16}
