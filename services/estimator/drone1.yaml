# drone1's estimator (orcamesh_estimator --config services/estimator/drone1.yaml), matching the
# simulator's defaults (common/world: camera 640x360, 92 deg, 0.16 m ahead of the body centre;
# tags of 0.2 m on the faces of a 0.25 m cube, i.e. 0.125 m from the centre).
mesh:
  drone: drone1
own_drone: drone1
camera: {width_px: 640, height_px: 360, hfov_deg: 92}
tags:
  - {id: 0, drone: drone1}
  - {id: 1, drone: drone1}
  - {id: 2, drone: drone1}
  - {id: 3, drone: drone1}
  - {id: 4, drone: drone2}
  - {id: 5, drone: drone2}
  - {id: 6, drone: drone2}
  - {id: 7, drone: drone2}
estimator:
  t_body_camera_m: [0.16, 0.0, 0.0]
  hull_offset_m: 0.125
  velocity_gain_per_s: 1.4       # the sim's dynamics.velocity_gain_per_s
  command_timeout_s: 0.5         # the sim's dynamics.command_timeout_s (then it hovers)
  other_accel_psd: 1.0
  coast_after_s: 0.2
  drop_after_s: 3.0
