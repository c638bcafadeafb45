# Four drones crossing: two pairs flying head-on along x and along a line at 60 deg to it,
# all meeting near the origin about 2 m up. Defaults for everything else.
seed: 4
duration_s: 25

drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, direction: [1, 0, 0], speed_mps: 0.7, altitude_m: 2.0}
  - name: drone2
    start: {position_m: [4.0, 0.0, 2.0], yaw_deg: 180}
    pilot: {type: straight, direction: [-1, 0, 0], speed_mps: 0.7, altitude_m: 2.0}
  - name: drone3
    start: {position_m: [-2.0, -3.464, 2.0], yaw_deg: 60}
    pilot: {type: straight, direction: [0.5, 0.866, 0], speed_mps: 0.7, altitude_m: 2.0}
  - name: drone4
    start: {position_m: [2.0, 3.464, 2.0], yaw_deg: -120}
    pilot: {type: straight, direction: [-0.5, -0.866, 0], speed_mps: 0.7, altitude_m: 2.0}
