# front_sides_active_yaw_level.yaml (three cameras, the gaze turning the heading, the crowd kept
# level whenever ORCA allows it), and never leaving the plane: when no velocity of the ORCA set
# keeps the pilot's vertical velocity, the least violation within that plane instead of a climb
# or a descent (avoid_in_plane_always; orca.hpp, "In the plane always", gives its cost). In the
# eight-drone swap kept level every contact left was a pair that had left the plane that way and
# then lost each other's tags, 0.25-0.6 m apart in height at about 1 m (issue 15,
# tests/experiments/results_scale/level_1000/).
# Measured worse: on seeds 1-800 of that swap 7 trials with contact (157, 313, 315, 320, 451,
# 681, 686) against 3 kept level (level_1000/planar/). In the crowd's centre the plane alone
# has no room: in 313 two drones that tracked each other to within 0.15 m, level, closed at
# 1.7 m/s and touched. The 3-D escape the level option keeps is needed there. Kept as an
# option, not recommended.
name: front_sides_active_yaw_planar
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
active_yaw: true
avoid_in_plane: true
avoid_in_plane_always: true
