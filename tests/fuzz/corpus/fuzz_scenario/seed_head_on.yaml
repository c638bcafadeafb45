# The paper's head-on experiment: two AR.Drone 2.0s flown straight at each other along the
# world x axis about 2 m above the ground by two operators who keep pushing forward and let
# ORCA change the motion. Every key not given here takes its documented default
# (common/world/include/orcamesh/world/scenario.hpp); the main ones are spelled out.
seed: 1
duration_s: 20
physics_rate_hz: 600

dynamics:
  tilt_max_rad: 0.21            # AR.Drone SDK euler_angle_max default (12 deg)
  attitude_time_constant_s: 0.1 # Engel et al. 2012 identified model
  drag_per_s: 0.58              # idem
  velocity_gain_per_s: 1.4
  vertical_time_constant_s: 0.7
  vz_max_mps: 0.7               # SDK control_vz_max default
  max_speed_mps: 3.0
  command_timeout_s: 0.5        # hover when commands stop

gusts:
  sigma_mps: 0.1
  correlation_time_s: 2.0

body:
  contact_radius_xy_m: 0.3      # physical contact ellipsoid (not the ORCA one)
  contact_half_height_m: 0.15
  tag_size_m: 0.2

camera:
  width_px: 640
  height_px: 360
  hfov_deg: 92
  rate_hz: 30
  noise_sigma: 0.5
  blur_sigma_px: 0.6
  exposure_time_s: 0.004

odometry:
  rate_hz: 60
  velocity_noise_mps: 0.03
  velocity_bias_sigma_mps: 0.02

mocap:
  rate_hz: 100
  position_noise_m: 0.0

drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    # tags default to ids 0..3 on the front/left/back/right faces
    pilot:
      type: straight
      direction: [1, 0, 0]
      speed_mps: 0.7
      altitude_m: 2.0
      start_time_s: 1.0
      reaction_time_s: 0.25
      jitter_sigma_mps: 0.05
  - name: drone2
    start: {position_m: [4.0, 0.0, 2.0], yaw_deg: 180}
    pilot:
      type: straight
      direction: [-1, 0, 0]
      speed_mps: 0.7
      altitude_m: 2.0
      start_time_s: 1.0
      reaction_time_s: 0.25
      jitter_sigma_mps: 0.05
