# Six drones for random traffic in a box (traffic_6.yaml): every trial draws each drone's start,
# course and speed (common/trial experiment.hpp, TrafficSpec), so the starts and pilots below are
# placeholders the draw replaces; names, tags and the pilots' human parameters (reaction time,
# stick jitter) are kept. Every other world parameter as head_on.scenario.yaml (the paper's
# AR.Drone defaults).
seed: 1
duration_s: 20
drones:
  - name: drone1
    start: {position_m: [-3, -3, 2], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [0, -3, 2], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone3
    start: {position_m: [3, -3, 2], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone4
    start: {position_m: [-3, 3, 2], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone5
    start: {position_m: [0, 3, 2], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone6
    start: {position_m: [3, 3, 2], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
camera:
  backlit_probability: 0.03
  backlit_glare_min: 0.85
  backlit_glare_max: 0.97
