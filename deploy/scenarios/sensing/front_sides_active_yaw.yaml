# front_sides.yaml's three cameras (276 deg around the drone), and the gaze turns the heading
# (active_yaw.yaml): the sweep covers the blind sector behind, and a track is centred in the
# camera that needs the least turn.
name: front_sides_active_yaw
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
active_yaw: true
