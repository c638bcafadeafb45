# The detector's file-source test: intrinsics from here (a video has no camera_info).
mesh:
  drone: drone1
camera: {width_px: 640, height_px: 360, hfov_deg: 92}
detector:
  default_tag_size_m: 0.2
tags:
  - {id: 4, drone: drone2}
