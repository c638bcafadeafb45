#!/usr/bin/env python3
"""Ground truth of a multi-host flight from the ground-truth logger's SQLite database.

  truth_check.py DB [--hover-stale DRONE]

Prints the number of motion-capture frames, the smallest centre distance between any two
drones and the smallest normalised contact distance
    d = sqrt(((dx^2 + dy^2) / (ra + rb)^2) + (dz^2 / (ha + hb)^2))
with r, h the contact ellipsoids' horizontal radius and half height from the database's drone
table (exact for identical z-aligned ellipsoids, whose Minkowski sum is the ellipsoid with the
summed semi-axes: contact iff d < 1). Exit 1 when d < 1 (a collision), when there are fewer
than 100 frames, or, with --hover-stale DRONE, when that drone's avoidance never reported
its stale-relative-states hover (mode_reason "hover_stale_relative",
avoidance::Mode::kHoverStaleRelative).
"""
import argparse
import itertools
import math
import sqlite3
import sys

ap = argparse.ArgumentParser()
ap.add_argument("db")
ap.add_argument("--hover-stale", default=None)
a = ap.parse_args()
con = sqlite3.connect(a.db)
shape = {n: (r, h) for n, r, h in con.execute("select name, contact_radius_xy_m, contact_half_height_m from drone")}
frames = {}
for stamp, drone, px, py, pz in con.execute("select stamp_s, drone, px, py, pz from mocap"):
    frames.setdefault(stamp, {})[drone] = (px, py, pz)
best_centre, best_norm, at = math.inf, math.inf, None
for stamp, bodies in frames.items():
    for (na, pa), (nb, pb) in itertools.combinations(sorted(bodies.items()), 2):
        dx, dy, dz = pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]
        ra, ha = shape[na]
        rb, hb = shape[nb]
        norm = math.sqrt((dx * dx + dy * dy) / (ra + rb) ** 2 + dz * dz / (ha + hb) ** 2)
        best_centre = min(best_centre, math.sqrt(dx * dx + dy * dy + dz * dz))
        if norm < best_norm:
            best_norm, at = norm, (stamp, na, nb)
ok = True
print(f"truth: {len(frames)} mocap frames of {len(shape)} drones; smallest centre distance {best_centre:.3f} m; "
      f"smallest normalised contact distance {best_norm:.3f} (contact below 1) between {at[1] if at else '-'} "
      f"and {at[2] if at else '-'}")
if len(frames) < 100:
    print("truth: FAIL: too few motion-capture frames")
    ok = False
if best_norm < 1.0:
    print("truth: FAIL: collision")
    ok = False
if a.hover_stale:
    n = con.execute("select count(*) from avoidance where drone = ? and mode_reason = 'hover_stale_relative'",
                    (a.hover_stale,)).fetchone()[0]
    print(f"truth: {a.hover_stale} avoidance status rows in stale-relative hover: {n}")
    ok = ok and n > 0
drops = list(con.execute("select table_name, dropped from drops where dropped > 0"))
if drops:
    print(f"truth: logger dropped rows: {drops}")
sys.exit(0 if ok else 1)
