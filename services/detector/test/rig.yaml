# The detector's rig test (detector_rig_dds_test): two drones, every drone with the paper's
# forward camera and a left camera (the same 640x360, 92 deg sensor turned 90 deg left).
seed: 1
duration_s: 20
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
  - name: drone2
    start: {position_m: [4.0, 0.0, 2.0], yaw_deg: 180}
