# front_sides_active_yaw_level.yaml (three cameras, the gaze, the crowd kept level), and the gaze
# told which cameras cannot see by their own images (active_yaw_image_blindness): a back-lit
# camera's frames hold no tag and too little contrast for one, the estimator reports it blind on
# relative_states after 0.5 s of them, and the gaze passes over it and sweeps the course with the
# seeing camera nearest the front. In the eight-drone swap 17 of the 28 pairs in contact over
# every batch had a back-lit camera, often one that never saw the other drone, which the gaze's
# lost-track rule cannot judge (issue 15).
name: front_sides_yaw_level_images
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
active_yaw: true
avoid_in_plane: true
active_yaw_image_blindness: true
