# Table I's head-on flight with the two drones 0.3 m apart in height (drone1 at 1.85 m, drone2 at
# 2.15 m): within the ellipsoids' combined half height, so still a collision course that ORCA's
# 3-D velocity obstacle may resolve by climbing or sinking as well as sideways.
# Every other world parameter as head_on.scenario.yaml (the paper's AR.Drone defaults).
seed: 1
duration_s: 16
drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 1.85], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [4.0, 0.0, 2.15], yaw_deg: 180}
    pilot: {type: straight, speed_mps: 0.7, direction: [-1, 0, 0], start_time_s: 1.0}
camera:
  backlit_probability: 0.03
  backlit_glare_min: 0.85
  backlit_glare_max: 0.97
