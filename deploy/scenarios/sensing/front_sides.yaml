# Three cameras of the AR.Drone's kind (640x360, 92 deg, 30 Hz each): the paper's forward camera
# and one to each side (mounting yaw +-90 deg, at the hull's side faces). Together they see 276 deg
# around the drone, with an 88 deg blind sector behind.
# The drones avoid in their horizontal plane whenever ORCA allows it (avoid_in_plane, drone/
# pipeline_config.hpp): these cameras look sideways, and a drone that climbs or descends to avoid
# loses the other's tags (seen from 17 deg below, a tag facing the camera at 1.3 m was never
# decoded), so the pair drifts into contact unseen (issue 15: 8 of 30 eight-drone swaps had
# contact without it).
name: front_sides
avoid_in_plane: true
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
