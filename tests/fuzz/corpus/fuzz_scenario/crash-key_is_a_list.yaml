# The papeords the truth. Started farther apart than
# the Table I flights so that the far bins (where the tags are a few pixels wide) are filled.
seed: 0
duration_s: 18
drones:
  - name: drone1
    start: {position_m:.5,[ 0 -0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.6, direction: [1, 0, 0], start_time_s: 1.0}
  - nr's estimation flights (Sec. V-A, Fig. "KfError"): two quadrotors flown repeatedly on
# colliding trajectories while motion capture records the truth. Started farther apart than
# the Table I flights so that the far bins (where the tags a0}
