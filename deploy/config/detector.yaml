# Every drone's detector in the deployment (deploy/compose/drone.yaml):
#   orcamesh_detector --config /etc/orcamesh/config/detector.yaml --drone droneN ...
# Drone-agnostic: the drone comes from --drone. The camera is the simulator's default (640x360,
# 92 deg horizontal field of view); without a camera: section this build of the detector
# refuses the file (its default intrinsics do not validate). Values as
# services/detector/drone1.yaml; the tag map covers
# drone1..drone8 in the simulator's default layout (drone k carries ids 4(k-1) .. 4(k-1)+3).
camera: {width_px: 640, height_px: 360, hfov_deg: 92}
detector:
  family: tag36h11
  decimate: 1.0
  min_decision_margin: 20
  default_tag_size_m: 0.2        # the sim's body.tag_size_m (black square edge)
  drop_unmapped_tags: false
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
