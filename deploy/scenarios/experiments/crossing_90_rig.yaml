# crossing_90.scenario.yaml with the sensing option front_sides (../sensing/front_sides.yaml): crossing_90.yaml's 108 seeded trials (the same seeds, operator variation and
# plain ORCA) with every drone carrying a forward camera and two side cameras (rig: front, left,
# right). Compare crossing_90.yaml (the paper's forward camera) and crossing_90_active_yaw.yaml.
# Run: orcamesh_experiments deploy/scenarios/experiments/crossing_90_rig.yaml --out results
sensing: ../sensing/front_sides.yaml
experiment:
  name: crossing_90_rig
  geometry: crossing_90
  kind: head_on
  scenario: crossing_90.scenario.yaml
  trials: 108
  first_seed: 1
  start_offset_sigma_m: [0.1, 0.1, 0.05]
  speed_sigma_mps: 0.05
  stop_after_pass_s: 1.5
scoring:
  outcome: {min_measured_estimates: 3, u_active_mps: 0.05, min_cosine: 0.0,
            min_dance_duration_s: 0.2, max_hold_s: 0.15, test: full_dot}
  error_bins: {min_distance_m: 0.0, bin_width_m: 0.5, bin_count: 16}
