# front_sides_active_yaw_level.yaml, and each seen drone placed behind each of its tags along
# the tag's own normal, estimated from its corners (tag_normal_placement; estimation's
# relative_estimator.hpp, "Tags by their normals"), instead of along the line of sight. Seen
# obliquely, two tags of one drone placed along the line of sight are 2 h sin(theta) apart (18 cm
# at 45 degrees); in the eight-drone swap the filter took that jump for a velocity 5 m/s off
# (issue 15, trial 320 of the planar batch), and lost the drone it was measuring.
# Measured: the tracks' mean position error at 0.5-1.5 m a third to a half lower, but no fewer
# contacts: 6 trials in 1000 of that swap (5 on seeds 1-800 against 3 kept level), none of them
# this flaw; most had a back-lit camera (tests/experiments/results_scale/level_1000/normals/).
# Kept as an option, not recommended.
name: front_sides_yaw_level_normals
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
active_yaw: true
avoid_in_plane: true
tag_normal_placement: true
