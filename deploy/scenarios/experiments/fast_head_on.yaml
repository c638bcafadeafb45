# Fast head-on, plain ORCA (the paper's avoidance): 108 trials of fast_head_on.scenario.yaml
# with Table I's operator variation. Compare fast_head_on_keep_right.yaml (the same trials
# with the keep-right passing rule).
# Run: orcamesh_experiments deploy/scenarios/experiments/fast_head_on.yaml --out results
experiment:
  name: fast_head_on
  kind: head_on
  scenario: fast_head_on.scenario.yaml
  trials: 108
  first_seed: 1
  start_offset_sigma_m: [0.1, 0.1, 0.05]
  speed_sigma_mps: 0.05
  stop_after_pass_s: 1.5
scoring:
  outcome: {min_measured_estimates: 3, u_active_mps: 0.05, min_cosine: 0.0,
            min_dance_duration_s: 0.2, max_hold_s: 0.15, test: full_dot}
  error_bins: {min_distance_m: 0.0, bin_width_m: 0.5, bin_count: 16}
