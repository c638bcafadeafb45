# front_sides_active_yaw_level.yaml, and each seen drone placed behind each of its tags along
# the tag's own normal, estimated from its corners (tag_normal_placement; estimation's
# relative_estimator.hpp, "Tags by their normals"), instead of along the line of sight. Seen
# obliquely, two tags of one drone placed along the line of sight are 2 h sin(theta) apart (18 cm
# at 45 degrees); in the eight-drone swap the filter took that jump for a velocity 5 m/s off
# (issue 15, trial 320 of the planar batch), and lost the drone it was measuring.
name: front_sides_yaw_level_normals
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
active_yaw: true
avoid_in_plane: true
tag_normal_placement: true
