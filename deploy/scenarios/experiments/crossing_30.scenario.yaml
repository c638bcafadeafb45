# Two drones crossing at 30 deg: drone1 along +x, drone2 along a heading 30 deg to its left, both
# at 0.7 m/s from 4 m out towards one crossing point at (0, 0, 2) that they would reach together.
# Each sees the other 75 deg off its heading on the way in (the forward camera's half field of
# view is 46 deg).
# Every other world parameter as head_on.scenario.yaml (the paper's AR.Drone defaults).
seed: 1
duration_s: 16
drones:
  - name: drone1
    start: {position_m: [-4, 0, 2], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [-3.4641016, -2, 2], yaw_deg: 30}
    pilot: {type: straight, speed_mps: 0.7, direction: [0.8660254, 0.5, 0], start_time_s: 1.0}
camera:
  backlit_probability: 0.03
  backlit_glare_min: 0.85
  backlit_glare_max: 0.97
