# The paper's non-cooperative experiment (Sec. V-B, Fig. "noncoop"): a quadrotor without
# tracking held stationary, and a user-controlled quadrotor with tracking flown directly at it
# along a straight line. drone2 never avoids (cooperative: false) and hovers in place.
seed: 1
duration_s: 16
drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    cooperative: false
    start: {position_m: [2.0, 0.0, 2.0], yaw_deg: 180}
    pilot: {type: stationary}
