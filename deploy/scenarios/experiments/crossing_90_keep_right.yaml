# crossing_90.scenario.yaml, 108 seeded trials with Table I's operator variation, avoidance: keep_right
# passing rule (common/avoidance keep_right.hpp). Compare crossing_90.yaml: the same trials, plain ORCA.
# Run: orcamesh_experiments deploy/scenarios/experiments/crossing_90_keep_right.yaml --out results
experiment:
  name: crossing_90_keep_right
  geometry: crossing_90
  kind: head_on
  scenario: crossing_90.scenario.yaml
  trials: 108
  first_seed: 1
  start_offset_sigma_m: [0.1, 0.1, 0.05]
  speed_sigma_mps: 0.05
  stop_after_pass_s: 1.5
pipeline:
  passing_rule: keep_right
scoring:
  outcome: {min_measured_estimates: 3, u_active_mps: 0.05, min_cosine: 0.0,
            min_dance_duration_s: 0.2, max_hold_s: 0.15, test: full_dot}
  error_bins: {min_distance_m: 0.0, bin_width_m: 0.5, bin_count: 16}
