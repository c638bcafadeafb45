# A fast drone overtaking a slow one on the same line: drone1 from 4 m behind at 1.0 m/s, drone2
# ahead at 0.3 m/s, both along +x, 0.1 m apart sideways. drone1 sees drone2 ahead the whole way;
# drone2 never sees drone1 (behind it), so drone1 avoids alone (one non-cooperative by design).
# Every other world parameter as head_on.scenario.yaml (the paper's AR.Drone defaults).
seed: 1
duration_s: 16
drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 1.0, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [0.0, 0.1, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 0.3, direction: [1, 0, 0], start_time_s: 1.0}
camera:
  backlit_probability: 0.03
  backlit_glare_min: 0.85
  backlit_glare_max: 0.97
