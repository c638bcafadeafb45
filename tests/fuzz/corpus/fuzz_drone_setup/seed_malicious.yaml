# A malicious operator: drone1 keeps steering at drone2, which is flown straight across.
seed: 11
duration_s: 20

drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: malicious, target: drone2, speed_mps: 0.8, lead_time_s: 0.5}
  - name: drone2
    start: {position_m: [2.0, -3.0, 2.0], yaw_deg: 90}
    pilot: {type: straight, direction: [0, 1, 0], speed_mps: 0.6, altitude_m: 2.0}
