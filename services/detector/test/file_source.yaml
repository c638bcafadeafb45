# Scenario of the detector's file-source test (orcamesh_detector --scenario this --drone drone1
# --source file:VIDEO): only its camera (the test video is 640x360; 92 deg as the simulator's
# default) and its drones' default tag layout (drone2 carries ids 4..7) matter, since no
# simulator runs.
seed: 1
duration_s: 10
camera: {width_px: 640, height_px: 360, hfov_deg: 92, rate_hz: 30}
drones:
  - name: drone1
    start: {position_m: [-2.0, 0.0, 2.0], yaw_deg: 0}
  - name: drone2
    start: {position_m: [2.0, 0.0, 2.0], yaw_deg: 180}
