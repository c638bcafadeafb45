# drone1's detector (orcamesh_detector --config services/detector/drone1.yaml).
# No camera: section, so the intrinsics come from rt/drone1/camera/camera_info.
mesh:
  drone: drone1
detector:
  family: tag36h11
  decimate: 1.0
  min_decision_margin: 20
  default_tag_size_m: 0.2        # the sim's body.tag_size_m (black square edge)
  drop_unmapped_tags: false
tags:                            # the sim's default layout: drone k carries ids 4(k-1) .. 4(k-1)+3
  - {id: 0, drone: drone1}
  - {id: 1, drone: drone1}
  - {id: 2, drone: drone1}
  - {id: 3, drone: drone1}
  - {id: 4, drone: drone2}
  - {id: 5, drone: drone2}
  - {id: 6, drone: drone2}
  - {id: 7, drone: drone2}
