# Head-on at 1.2 m/s each (issue 15's "fast head-on"): the paper's Table I flight
# (head_on.scenario.yaml: the same drones, start points, camera and back-lit rate) with both
# operators pushing the stick further, 2.4 m/s closing instead of 1.4. The drones first see each
# other about 3 s before they would meet (1.4 m/s: about 5 s), so there is less time to pick a
# side and less time for the estimates to settle before ORCA has to.
seed: 1
duration_s: 12
drones:
  - name: drone1
    start: {position_m: [-4.0, 0.0, 2.0], yaw_deg: 0}
    pilot: {type: straight, speed_mps: 1.2, direction: [1, 0, 0], start_time_s: 1.0}
  - name: drone2
    start: {position_m: [4.0, 0.0, 2.0], yaw_deg: 180}
    pilot: {type: straight, speed_mps: 1.2, direction: [-1, 0, 0], start_time_s: 1.0}
camera:
  backlit_probability: 0.03
  backlit_glare_min: 0.85
  backlit_glare_max: 0.97
