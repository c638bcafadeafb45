# The paper's collision-avoidance flights (Sec. V-B, Table I): two AR.Drones flown at each
# other along the world x axis about 2 m above the ground by two operators who keep pushing
# the stick forward and let ORCA change the motion. Every other world parameter keeps the
# world core's AR.Drone 2.0 default (common/world/include/orcamesh/world/scenario.hpp), among
# them the indoor magnetic distortion of each drone's heading estimate
# (odometry.magnetic_heading_error_rad, 3 deg over a 4 m period), which makes the two drones'
# world-aligned frames rotate differently during the approach: the asymmetric sensing of
# relative velocity that the paper names as the cause of its reciprocal dances.
seed: 1
duration_s: 16
drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [4.0, 0.0, 2.0], yaw_deg: 180}
    pilot: {type: straight, speed_mps: 0.7, direction: [-1, 0, 0], start_time_s: 1.0}
# Back-lit trials: in some of the paper's trials one drone never tracked the other. Modelled
# here as that drone's camera facing a bright source (window, lamp) for the trial: veiling
# glare removes 85-97 % of the image contrast, and the AprilTag detector, on those images,
# fails to decode the other drone's tag at any distance or only at close range. The rate,
# 3 % per drone (about 6 % of trials with one back-lit drone), is argued from the paper's
# 6 of 108 trials, not measured: the paper gives no photometric data of its lab.
camera:
  backlit_probability: 0.03
  backlit_glare_min: 0.85
  backlit_glare_max: 0.97
