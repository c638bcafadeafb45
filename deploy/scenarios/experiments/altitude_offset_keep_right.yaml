# altitude_offset.scenario.yaml (head-on, 0.3 m apart in height), 108 seeded trials with Table I's operator variation,
# avoidance: keep_right passing rule (common/avoidance keep_right.hpp). Compare altitude_offset.yaml: the same trials, plain ORCA.
# Part of the scenario suite (issue 15); Monte Carlo at scale: --trials N --shard K/N, deploy/slurm/.
experiment:
  name: altitude_offset_keep_right
  geometry: altitude_offset
  kind: head_on
  scenario: altitude_offset.scenario.yaml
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
