# front_sides_active_yaw_level.yaml (three cameras, the gaze turning the heading, the crowd kept
# level), and a lost drone given a wider berth: while a track coasts, ORCA avoids it as a drone
# grown by two standard deviations of its predicted position, each semi-axis by at most 0.45 m
# (one more ORCA radius), never so far that the track would already be in contact
# (avoidance.hpp, coasting_margin_sigmas). In the eight-drone swap kept level, every contact left
# was a pair 0.2-0.5 m apart in height that lost each other near, whose coasted tracks drifted
# 0.5 m or more before they touched (issue 15, tests/experiments/results_scale/level_1000/).
# Measured worse: on seeds 1-200 of that swap 4 trials with contact (59, 70, 150, 179), against 1
# kept level without the margin (level_1000/margin/); a traced trial's coasted track was 1-3.6 m
# off, beyond any margin that leaves the crowd room. Kept as an option, not recommended.
name: front_sides_yaw_level_margin
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
active_yaw: true
avoid_in_plane: true
coasting_margin_sigmas: 2.0
coasting_margin_max_m: 0.45
