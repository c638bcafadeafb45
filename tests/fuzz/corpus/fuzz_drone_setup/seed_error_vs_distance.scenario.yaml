# The paper's estimation flights (Sec. V-A, Fig. "KfError"): two quadrotors flown repeatedly on
# colliding trajectories while motion capture records the truth. Started farther apart than
# the Table I flights so that the far bins (where the tags are a few pixels wide) are filled.
seed: 1
duration_s: 18
drones:
  - name: drone1
    start: {position_m: [-5.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.6, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [5.0, 0.0, 2.0], yaw_deg: 180}
    pilot: {type: straight, speed_mps: 0.6, direction: [-1, 0, 0], start_time_s: 1.0}
