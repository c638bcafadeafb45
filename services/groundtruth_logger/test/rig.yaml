# The logger's rig scenario (recording_test, logger_rig_dds_test): two drones hovering 4 m apart,
# every drone with a rig of three cameras, the paper's forward one and the same sensor turned
# 90 deg left and right. Only the drones, tags and the rig's camera names matter to the logger.
seed: 5
duration_s: 600
rig:
  - {name: front}
  - {name: left, yaw_deg: 90, position_body_m: [0.0, 0.16, 0.0]}
  - {name: right, yaw_deg: -90, position_body_m: [0.0, -0.16, 0.0]}
drones:
  - name: drone1
    start: {position_m: [-2.0, 0.0, 2.0], yaw_deg: 0}
  - name: drone2
    start: {position_m: [2.0, 0.0, 2.0], yaw_deg: 180}
