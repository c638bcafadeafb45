# The stationary non-cooperative drone: the cooperative drone's ORCA correction against the
# paper's exponential convergence (2^(-t/dt) for instantaneous dynamics, e^(-k t / 2) for a
# vehicle that follows its command with gain k).
experiment:
  name: noncooperative
  kind: noncooperative
  scenario: noncooperative.scenario.yaml
  trials: 12
  first_seed: 1001
  start_offset_sigma_m: [0.1, 0.1, 0.05]
  speed_sigma_mps: 0.05
  stop_after_pass_s: 1.5
