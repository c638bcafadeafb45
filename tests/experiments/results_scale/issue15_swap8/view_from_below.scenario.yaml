# The lower drone's forward camera facing drone2's tag head-on, drone2 0.4 m higher (1.3 m away):
# build/common/world/world_snapshot --scenario THIS --time 0.2 --out DIR renders what drone1 sees.
seed: 1
duration_s: 10
drones:
  - name: drone1
    start: {position_m: [0.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.7, direction: [0, 1, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [1.3, 0.0, 2.4], yaw_deg: 180}
    pilot: {type: straight, speed_mps: 0.75, direction: [-0.34, 0.94, 0], start_time_s: 1.0}
