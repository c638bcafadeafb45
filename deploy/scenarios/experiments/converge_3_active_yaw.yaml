# converge_3.yaml's 108 seeded trials (the same seeds, operator variation and plain ORCA, the paper's
# single forward camera) with active yaw (common/avoidance gaze.hpp): each drone sweeps its heading
# +-1 rad about its course every 4 s while it tracks nobody within 6 m, and turns to centre the
# nearest track (coasting ones first) in its camera; the pilots' course is kept in the world frame.
# Run: orcamesh_experiments deploy/scenarios/experiments/converge_3_active_yaw.yaml --out results
experiment:
  name: converge_3_active_yaw
  geometry: converge_3
  kind: head_on
  scenario: converge_3.scenario.yaml
  trials: 108
  first_seed: 1
  start_offset_sigma_m: [0.1, 0.1, 0.05]
  speed_sigma_mps: 0.05
  stop_after_pass_s: 1.5
pipeline:
  active_yaw: true
scoring:
  outcome: {min_measured_estimates: 3, u_active_mps: 0.05, min_cosine: 0.0,
            min_dance_duration_s: 0.2, max_hold_s: 0.15, test: full_dot}
  error_bins: {min_distance_m: 0.0, bin_width_m: 0.5, bin_count: 16}
