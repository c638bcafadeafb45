# Four drones, two crossing pairs: each pair crosses at 40 deg off head-on (140 deg between the
# two flight directions), the pairs' crossing points 5 m apart along y, about 2 m up.
#
# Why this geometry (camera-only avoidance, the paper's setup): a drone can only avoid what its
# forward camera sees, 92 deg horizontal field of view (the AR.Drone 2.0's, +-46 deg about its
# heading). Two drones flying straight at the same speed towards one crossing point see each
# other at a bearing of (180 deg - angle between their directions) / 2 off their headings the
# whole way in: head-on 0 deg, this file's pairs 20 deg (inside the +-46 deg, with room for the
# turn of the avoidance manoeuvre), a 90 deg crossing 45 deg (at the edge), the former 60 deg
# crossing of this file 60 deg (OUTSIDE: its drone2/drone4 pair flew into each other, each
# invisible to the other; normalised contact distance 0.889). Two lines crossing at one point
# can never keep all four drones' conflicts inside the camera (the two angles between the lines
# add up to 180 deg, and both would need to be >= 92 deg + margin), so the four drones fly two
# crossings, one per pair, at shallow angles:
#   pair A: drone1 (from -x) and drone2 (from +x) cross at (0, -2.5)
#   pair B: drone3 (from -x) and drone4 (from +x) cross at (0, +2.5)
# All four climb in y at the same rate (direction y component +0.342), so drone1/drone3 and
# drone2/drone4 fly parallel 4.7 m apart and never converge, and each drone of one pair passes
# the oncoming drone of the other pair at about 5 m (in view ahead of it, no conflict). The
# avoidance turns move drones sideways towards the other pair's lane, so the spacing between the
# pairs is the margin for that (figures below). The encounters happen about 7 s in (4.26 m from
# each start to its crossing point at 0.7 m/s after the pilots start at 1 s).
#
# LIMITATION (the paper's own stated drawback of camera-only sensing): a drone approaching from
# outside the camera's field of view, from the side or from behind, is not seen and cannot be
# avoided, unless the other drone sees it and avoids alone. A crossing steeper than about 90 deg
# (bearing > 46 deg minus the manoeuvre) is such a case; this scenario deliberately stays
# inside what a forward camera can handle and is not a test of that case.
#
# Checked in process (orcamesh_experiments, kind head_on on this scenario, seeds 1..6, start
# offsets sigma [0.1, 0.1, 0.05] m, speed sigma 0.05 m/s, full 25 s): no collision in 6 of 6
# trials; both crossings avoided ("smooth") in 12 of 12, closest centre distance within a pair
# 1.15 m (normalised 1.92; the former 60 deg file: contact in 4 of 4). Between the pairs the
# closest was 1.32 m (normalised 2.19), drone1 and drone3: the parallel neighbours, never in
# each other's view, drawn together by their avoidance turns; that is the margin the 5 m pair
# spacing buys, and it is what would shrink first with a smaller spacing.
seed: 4
duration_s: 25

drones:
  - name: drone1
    start: {position_m: [-4.0, -3.956, 2.0], yaw_deg: 20}
    pilot: {type: straight, direction: [0.9397, 0.3420, 0], speed_mps: 0.7, altitude_m: 2.0}
  - name: drone2
    start: {position_m: [4.0, -3.956, 2.0], yaw_deg: 160}
    pilot: {type: straight, direction: [-0.9397, 0.3420, 0], speed_mps: 0.7, altitude_m: 2.0}
  - name: drone3
    start: {position_m: [-4.0, 1.044, 2.0], yaw_deg: 20}
    pilot: {type: straight, direction: [0.9397, 0.3420, 0], speed_mps: 0.7, altitude_m: 2.0}
  - name: drone4
    start: {position_m: [4.0, 1.044, 2.0], yaw_deg: 160}
    pilot: {type: straight, direction: [-0.9397, 0.3420, 0], speed_mps: 0.7, altitude_m: 2.0}
