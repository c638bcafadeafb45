# Table I's setup (table1_head_on.yaml: the same scenario, 108 seeds, operator variation and
# scoring) with the keep-right passing rule (common/avoidance keep_right.hpp) instead of the
# paper's plain ORCA: the same trials, every drone passing near-symmetric encounters on its own
# right. table1_head_on.yaml stays plain ORCA and reproduces the paper's table.
# Run: orcamesh_experiments deploy/scenarios/experiments/table1_head_on_keep_right.yaml --out results
experiment:
  name: table1_head_on_keep_right
  geometry: table1_head_on
  kind: head_on
  scenario: head_on.scenario.yaml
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
