# converge_3.scenario.yaml with a forward+side camera rig (see below); the world, drones and pilots unchanged.
# Three drones converging 120 deg apart: on a circle of radius 4 m about (0, 0, 2), each facing
# the centre and flying through it at 0.7 m/s; all three would meet there together. Each sees
# the other two 30 deg off its heading, inside the forward camera's 92 deg field of view.
# Every other world parameter as head_on.scenario.yaml (the paper's AR.Drone defaults).
seed: 1
duration_s: 18
drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [2.0, 3.4641016, 2.0], yaw_deg: -120}
    pilot: {type: straight, speed_mps: 0.7, direction: [-0.5, -0.8660254, 0], start_time_s: 1.0}
  - name: drone3
    start: {position_m: [2.0, -3.4641016, 2.0], yaw_deg: 120}
    pilot: {type: straight, speed_mps: 0.7, direction: [-0.5, 0.8660254, 0], start_time_s: 1.0}
camera:
  backlit_probability: 0.03
  backlit_glare_min: 0.85
  backlit_glare_max: 0.97
# The sensing of converge_3.yaml's "rig" twin (issue 15): every drone carries three cameras of the
# AR.Drone's kind (640x360, 92 deg, 30 Hz): the paper's forward camera and one to each side
# (mounting yaw +-90 deg, at the hull's side faces), so together they see 276 deg around the drone
# (a 88 deg blind sector behind). Everything else as the scenario it extends.
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
