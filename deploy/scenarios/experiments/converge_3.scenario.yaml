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
