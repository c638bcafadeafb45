# 8 drones swapping antipodes on a circle: radius 4 m about (0, 0, 2), each facing the centre and
# flying through it at 0.7 m/s to the opposite point; all 8 would meet at the centre together.
# Each sees only the drones within 46 deg of its heading (the forward camera's half field of view).
# Every other world parameter as head_on.scenario.yaml (the paper's AR.Drone defaults).
seed: 1
duration_s: 18
drones:
  - name: drone1
    start: {position_m: [-4, 0, 2], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [-2.8284271, -2.8284271, 2], yaw_deg: 45}
    pilot: {type: straight, speed_mps: 0.7, direction: [0.7071068, 0.7071068, 0], start_time_s: 1.0}
  - name: drone3
    start: {position_m: [0, -4, 2], yaw_deg: 90}
    pilot: {type: straight, speed_mps: 0.7, direction: [0, 1, 0], start_time_s: 1.0}
  - name: drone4
    start: {position_m: [2.8284271, -2.8284271, 2], yaw_deg: 135}
    pilot: {type: straight, speed_mps: 0.7, direction: [-0.7071068, 0.7071068, 0], start_time_s: 1.0}
  - name: drone5
    start: {position_m: [4, 0, 2], yaw_deg: 180}
    pilot: {type: straight, speed_mps: 0.7, direction: [-1, 0, 0], start_time_s: 1.0}
  - name: drone6
    start: {position_m: [2.8284271, 2.8284271, 2], yaw_deg: -135}
    pilot: {type: straight, speed_mps: 0.7, direction: [-0.7071068, -0.7071068, 0], start_time_s: 1.0}
  - name: drone7
    start: {position_m: [0, 4, 2], yaw_deg: -90}
    pilot: {type: straight, speed_mps: 0.7, direction: [0, -1, 0], start_time_s: 1.0}
  - name: drone8
    start: {position_m: [-2.8284271, 2.8284271, 2], yaw_deg: -45}
    pilot: {type: straight, speed_mps: 0.7, direction: [0.7071068, -0.7071068, 0], start_time_s: 1.0}
camera:
  backlit_probability: 0.03
  backlit_glare_min: 0.85
  backlit_glare_max: 0.97
