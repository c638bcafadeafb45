# The paper's non-cooperative experiment: drone1 is flown on a colliding course at a
# stationary drone2 that hovers and never avoids (its pilot leaves the sticks alone and it
# runs no avoidance: cooperative: false). drone1's ORCA must take all the responsibility.
seed: 7
duration_s: 20

drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, direction: [1, 0, 0], speed_mps: 0.7, altitude_m: 2.0}
  - name: drone2
    start: {position_m: [0.0, 0.0, 2.0], yaw_deg: 180}
    cooperative: false
    pilot: {type: stationary}
