# Every drone's estimator in the deployment (deploy/compose/drone.yaml):
#   orcamesh_estimator --config /etc/orcamesh/config/estimator.yaml --drone droneN ...
# Drone-agnostic: own_drone defaults to --drone. Values as services/estimator/drone1.yaml
# (the simulator's defaults: camera 640x360, 92 deg, 0.16 m ahead of the body centre; tags of
# 0.2 m on the faces of a 0.25 m cube); the tag map covers drone1..drone8 (ids 4(k-1) .. +3).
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
  - {id: 8, drone: drone3}
  - {id: 9, drone: drone3}
  - {id: 10, drone: drone3}
  - {id: 11, drone: drone3}
  - {id: 12, drone: drone4}
  - {id: 13, drone: drone4}
  - {id: 14, drone: drone4}
  - {id: 15, drone: drone4}
  - {id: 16, drone: drone5}
  - {id: 17, drone: drone5}
  - {id: 18, drone: drone5}
  - {id: 19, drone: drone5}
  - {id: 20, drone: drone6}
  - {id: 21, drone: drone6}
  - {id: 22, drone: drone6}
  - {id: 23, drone: drone6}
  - {id: 24, drone: drone7}
  - {id: 25, drone: drone7}
  - {id: 26, drone: drone7}
  - {id: 27, drone: drone7}
  - {id: 28, drone: drone8}
  - {id: 29, drone: drone8}
  - {id: 30, drone: drone8}
  - {id: 31, drone: drone8}
estimator:
  t_body_camera_m: [0.16, 0.0, 0.0]
  hull_offset_m: 0.125
  velocity_gain_per_s: 1.4       # the sim's dynamics.velocity_gain_per_s
  command_timeout_s: 0.5         # the sim's dynamics.command_timeout_s (then it hovers)
  other_accel_psd: 1.0
  coast_after_s: 0.2
  drop_after_s: 3.0
