# Three cameras of the AR.Drone's kind (640x360, 92 deg, 30 Hz each): the paper's forward camera
# and one to each side (mounting yaw +-90 deg, at the hull's side faces). Together they see 276 deg
# around the drone, with an 88 deg blind sector behind.
name: front_sides
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
