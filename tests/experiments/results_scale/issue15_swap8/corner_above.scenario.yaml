# Issue 15, what loses a neighbour: drone2 0.4 m above drone1 and 1.3 m to its side, both flying
# +y (drone2 drifting towards drone1 at 0.25 m/s); drone1 sees drone2 in its right camera's centre,
# drone2's tag cube shows it a corner (45 deg to two faces), drone2 sees drone1 at 45 deg.
seed: 1
duration_s: 10
drones:
  - name: drone1
    start: {position_m: [0.0, 0.0, 2.0], yaw_deg: 90}
    pilot: {type: straight, speed_mps: 0.7, direction: [0, 1, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [1.3, 0.0, 2.4], yaw_deg: 135}
    pilot: {type: straight, speed_mps: 0.75, direction: [-0.34, 0.94, 0], start_time_s: 1.0}
