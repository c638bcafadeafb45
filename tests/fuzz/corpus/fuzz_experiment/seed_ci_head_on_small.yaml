# A small seeded head-on batch for CI (the full Table I batch is a documented command).
experiment:
  name: ci_head_on_small
  kind: head_on
  scenario: head_on.scenario.yaml
  trials: 4
  first_seed: 1
  start_offset_sigma_m: [0.1, 0.1, 0.05]
  speed_sigma_mps: 0.05
  stop_after_pass_s: 1.5
