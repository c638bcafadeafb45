# crossing_90.scenario.yaml with a forward+side camera rig (see below); the world, drones and pilots unchanged.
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
# The sensing of crossing_90.yaml's "rig" twin (issue 15): every drone carries three cameras of the
# AR.Drone's kind (640x360, 92 deg, 30 Hz): the paper's forward camera and one to each side
# (mounting yaw +-90 deg, at the hull's side faces), so together they see 276 deg around the drone
# (a 88 deg blind sector behind). Everything else as the scenario it extends.
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
