# front_sides_active_yaw.yaml (three cameras, the gaze turning the heading), and the crowd kept
# level: ORCA avoids in the horizontal plane whenever its set allows it (avoid_in_plane), so a
# neighbour stays at the cameras' height. A drone 0.3-0.8 m above or below another drops out of
# its cameras (vertical view, and the rotor frame hides the tags from below), and in the
# eight-drone swap every contact with front_sides_active_yaw was such a pair (issue 15).
name: front_sides_active_yaw_level
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
active_yaw: true
avoid_in_plane: true
