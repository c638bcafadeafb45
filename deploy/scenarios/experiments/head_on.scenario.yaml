# The paper's collision-avoidance flights (Sec. V-B, Table I): two AR.Drones flown at each
# other along the world x axis about 2 m above the ground by two operators who keep pushing
# the stick forward and let ORCA change the motion. Every other world parameter keeps the
# world core's AR.Drone 2.0 default (common/world/include/orcamesh/world/scenario.hpp).
seed: 1
duration_s: 16
drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [4.0, 0.0, 2.0], yaw_deg: 180}
    pilot: {type: straight, speed_mps: 0.7, direction: [-1, 0, 0], start_time_s: 1.0}
