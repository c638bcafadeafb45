# The side-camera flight of side_camera_test.sh: drone2 flies beside drone1, 2 m to its left, on
# a parallel course at the same speed, so drone2 stays about 90 deg off drone1's heading, far
# outside the forward camera's 92 deg field of view, for the whole flight. Every drone carries
# the paper's forward camera and a left camera (the same 640x360, 92 deg, 30 Hz sensor turned
# 90 deg left, at the hull's left face): drone1 sees drone2 only through its left camera, and
# drone2, with drone1 on its right, sees nothing. Every other key takes its documented default
# (the paper's AR.Drone values, as head_on.yaml).
seed: 3
duration_s: 8
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
drones:
  - name: drone1
    start: {position_m: [-2.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, direction: [1, 0, 0], speed_mps: 0.4, altitude_m: 2.0, start_time_s: 1.0}
  - name: drone2
    start: {position_m: [-2.0, 2.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, direction: [1, 0, 0], speed_mps: 0.4, altitude_m: 2.0, start_time_s: 1.0}
