# Two drones crossing at 90 deg: drone1 along +x, drone2 along +y, both at 0.7 m/s towards one
# crossing point at (0, 0, 2) that they would reach together. Each sees the other 45 deg off its
# heading the whole way in, at the edge of the forward camera's 92 deg field of view, so in many
# trials one drone never sees the other (one non-cooperative) and the other avoids alone.
# Every other world parameter as head_on.scenario.yaml (the paper's AR.Drone defaults).
seed: 1
duration_s: 16
drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [0.0, -4.0, 2.0], yaw_deg: 90}
    pilot: {type: straight, speed_mps: 0.7, direction: [0, 1, 0], start_time_s: 1.0}
camera:
  backlit_probability: 0.03
  backlit_glare_min: 0.85
  backlit_glare_max: 0.97
