# corner_above.scenario.yaml with both drones at 2.0 m: the same bearings, no height offset.
seed: 1
duration_s: 10
drones:
  - name: drone1
    start: {position_m: [0.0, 0.0, 2.0], yaw_deg: 90}
    pilot: {type: straight, speed_mps: 0.7, direction: [0, 1, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [1.3, 0.0, 2.0], yaw_deg: 135}
    pilot: {type: straight, speed_mps: 0.75, direction: [-0.34, 0.94, 0], start_time_s: 1.0}
