# Test scenario of the control-path shells: drone1 and drone2 hover 4 m apart at 2 m, facing
# each other (no pilot process runs, so neither gets a command: both hover). drone1's camera
# sees drone2's front tag (id 4) straight ahead at 4 m.
seed: 3
duration_s: 600
camera:
  width_px: 640
  height_px: 360
  hfov_deg: 92
  rate_hz: 30
# This test compares the estimate with truth in world axes; the default indoor heading distortion
# of the on-board yaw (about 3 deg, common/world) would rotate the estimate by up to 0.2 m at 4 m,
# so this quiet world turns it off (the distortion has its own tests in world_test).
odometry:
  magnetic_heading_error_rad: 0.0
drones:
  - name: drone1
    start: {position_m: [-2.0, 0.0, 2.0], yaw_deg: 0}
  - name: drone2
    start: {position_m: [2.0, 0.0, 2.0], yaw_deg: 180}
