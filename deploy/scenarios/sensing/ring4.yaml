# Four cameras of the AR.Drone's kind (640x360, 92 deg, 30 Hz each), one per face of the hull
# (mounting yaw 0, 90, 180, -90 deg): together they see all around the drone, each pair of
# neighbours overlapping by 2 deg at the edges.
name: ring4
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: back, yaw_deg: 180, position_body_m: [-0.16, 0.0, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
