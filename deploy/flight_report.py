#!/usr/bin/env python3
"""Result of a two-drone head-on mesh flight (deploy/run-mesh.sh), from the ground truth.

  flight_report.py RUN_DIR [--score-log EXE] [--check]

RUN_DIR is a run folder of deploy/run-mesh.sh: db/groundtruth_*.db (the ground-truth logger),
monitor.json (the monitor's one-shot report with the isolation check) and world/sim.log.

From the logger's motion capture (truth) and avoidance status (what each drone commanded):
  collision      smallest normalised contact distance d < 1, with
                 d = sqrt((dx^2 + dy^2)/(ra + rb)^2 + dz^2/(ha + hb)^2)
                 (r, h: the contact ellipsoids' horizontal radius and half height from the
                 database; exact for identical z-aligned ellipsoids); the simulator's own count
                 of collisions is printed beside it
  passed         the drones' x order at the end is the opposite of the start (they got by)
  avoided        the drone's command left its pilot's preferred velocity (|cmd - pref| > 0.05 m/s)
                 before the pass
  resumed        once past (from 1.5 s after the x order swapped to the end), at least 90 % of
                 the drone's commands are within 0.05 m/s of its pilot's preferred velocity
  outcome        the scoring core's class of the pair (smooth / reciprocal_dance /
                 one_non_cooperative ...), from `orcamesh_score_log DB` when --score-log is given
  monitor        isolation check and topic rates from monitor.json
With --check the exit status is 1 unless: no collision (logger truth and sim), enough motion
capture, both passed, both resumed, the isolation check passed, and (with --score-log) the
scoring core found no collision.
"""
import argparse
import glob
import json
import math
import os
import re
import sqlite3
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("run_dir")
ap.add_argument("--score-log", default=None, help="orcamesh_score_log executable")
ap.add_argument("--check", action="store_true")
a = ap.parse_args()

fails = []


def fail(what):
    fails.append(what)
    print(f"flight: FAIL: {what}")


dbs = sorted(glob.glob(os.path.join(a.run_dir, "db", "*.db")))
if not dbs:
    fail(f"no logger database in {a.run_dir}/db")
    sys.exit(1)
db = dbs[-1]
con = sqlite3.connect(db)
shape = {n: (r, h) for n, r, h in con.execute("select name, contact_radius_xy_m, contact_half_height_m from drone")}
names = sorted(shape)
print(f"flight: database {db}; drones {', '.join(names)}")
bag = db[:-3] + "_bag"
if os.path.isdir(bag):
    print(f"flight: ROS 2 bag {bag} (rosbag2 sqlite3: ros2 bag info/play; scored the same: "
          f"orcamesh_bag_to_log BAG --db OUT.db, then orcamesh_score_log OUT.db)")
if len(names) != 2:
    fail(f"expected two drones, the database has {len(names)}")
    sys.exit(1)
d1, d2 = names
frames = {}
for stamp, drone, px, py, pz in con.execute("select stamp_s, drone, px, py, pz from mocap order by stamp_s"):
    frames.setdefault(stamp, {})[drone] = (px, py, pz)
both = [(t, b[d1], b[d2]) for t, b in sorted(frames.items()) if d1 in b and d2 in b]
if len(both) < 100:
    fail(f"only {len(both)} motion-capture frames with both drones")
    sys.exit(1)
(r1, h1), (r2, h2) = shape[d1], shape[d2]
min_norm, min_centre, t_min = math.inf, math.inf, None
for t, p, q in both:
    dx, dy, dz = q[0] - p[0], q[1] - p[1], q[2] - p[2]
    norm = math.sqrt((dx * dx + dy * dy) / (r1 + r2) ** 2 + dz * dz / (h1 + h2) ** 2)
    centre = math.sqrt(dx * dx + dy * dy + dz * dz)
    min_centre = min(min_centre, centre)
    if norm < min_norm:
        min_norm, t_min = norm, t
t0 = both[0][0]
collision = min_norm < 1.0
print(f"flight: collision: {'YES' if collision else 'no'} (truth: {len(both)} mocap frames, smallest centre distance "
      f"{min_centre:.3f} m, smallest normalised contact distance {min_norm:.3f} at t={t_min - t0:.2f} s; contact below 1)")
if collision:
    fail("collision in ground truth")

sim_log = os.path.join(a.run_dir, "world", "sim.log")
sim = open(sim_log).read() if os.path.exists(sim_log) else ""
m = re.search(r"sim_time_s=(\S+) collisions=(\d+) slips=(\d+)", sim)
if m:
    print(f"flight: simulator: sim_time_s={m.group(1)} collisions={m.group(2)} slips={m.group(3)}")
    if int(m.group(2)) != 0:
        fail(f"the simulator counted {m.group(2)} collisions")
else:
    fail("the simulator did not report the end of its scenario")

sign0 = math.copysign(1.0, both[0][2][0] - both[0][1][0])
sign_end = math.copysign(1.0, both[-1][2][0] - both[-1][1][0])
passed = sign0 != sign_end
t_pass = next((t for t, p, q in both if math.copysign(1.0, q[0] - p[0]) != sign0), None)
print(f"flight: passed: {'yes' if passed else 'NO'} (x order {d1}{'<' if sign0 > 0 else '>'}{d2} at start, "
      f"{'<' if sign_end > 0 else '>'} at end" + (f", swapped at t={t_pass - t0:.2f} s)" if t_pass else ")"))
if not passed:
    fail("the drones did not pass each other")

for d in names:
    rows = list(con.execute("select stamp_s, pref_x, pref_y, pref_z, cmd_x, cmd_y, cmd_z, mode from avoidance "
                            "where drone = ? order by stamp_s", (d,)))
    dev = [(r[0], math.dist(r[1:4], r[4:7])) for r in rows]
    if not rows or t_pass is None:
        fail(f"{d}: no avoidance status rows" if not rows else f"{d}: no pass to judge resumption by")
        continue
    before = [x for t, x in dev if t < t_pass]
    after = [x for t, x in dev if t >= t_pass + 1.5]
    max_before = max(before, default=0.0)
    within = sum(1 for x in after if x <= 0.05)
    frac = within / len(after) if after else 0.0
    resumed = bool(after) and frac >= 0.9
    med_after = sorted(after)[len(after) // 2] if after else math.nan
    print(f"flight: {d}: avoided: {'yes' if max_before > 0.05 else 'no'} (largest |cmd - pref| before the pass "
          f"{max_before:.3f} m/s); resumed pilot velocity: {'yes' if resumed else 'NO'} ({within}/{len(after)} commands "
          f"within 0.05 m/s from 1.5 s after the pass, median |cmd - pref| {med_after:.4f} m/s)")
    if not resumed:
        fail(f"{d} did not resume its pilot's velocity after the pass")

if a.score_log:
    out = subprocess.run([a.score_log, db], capture_output=True, text=True)
    if out.returncode != 0:
        fail(f"orcamesh_score_log failed: {out.stderr.strip()}")
    else:
        for line in out.stdout.splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) == 6 and cells[0] == f"{d1}-{d2}":
                print(f"flight: outcome (scoring core): {cells[1]}; collision {cells[2]}; min centre distance "
                      f"{cells[3]} m; min normalised distance {cells[4]}; relative states measured {cells[5]}")
                if cells[2] != "no":
                    fail("the scoring core found a collision")
                break
        else:
            fail("orcamesh_score_log printed no row for the pair")

mon_path = os.path.join(a.run_dir, "monitor.json")
if os.path.exists(mon_path):
    mon = json.load(open(mon_path))
    iso = mon.get("isolation", {})
    print(f"monitor: isolation: {'OK' if iso.get('ok') else 'FAILED'} ({iso.get('control_participants')} control-path "
          f"participants, {iso.get('control_readers')} readers, {len(iso.get('violations', []))} violations)")
    if not iso.get("ok"):
        fail(f"isolation check: {iso}")
    if iso.get("control_participants") != 3 * len(names):
        fail(f"isolation check saw {iso.get('control_participants')} control-path participants, expected {3 * len(names)}")
    rates = []
    for t in mon.get("topics", []):
        if t.get("rate_hz") is not None and (t["topic"].startswith("rt/") and
                                             not t["topic"].endswith("mesh/stats")):
            rates.append(f"{t['topic'][3:]} {t['rate_hz']:.1f}")
    print(f"monitor: rates (Hz, {mon.get('measured_s', 0):.1f} s during the flight): " + ", ".join(rates))
else:
    fail("no monitor report (monitor.json)")

if fails:
    print(f"flight: FAILED ({len(fails)}): " + "; ".join(fails))
else:
    print("flight: OK")
sys.exit(1 if (a.check and fails) else 0)
