#!/usr/bin/env python3
"""Checks the side-camera flight (side_camera_test.sh, tests/pipeline/side_camera.yaml) from the
logger's database and the services' counters lines of a deploy/run-mesh.sh run folder.

  side_camera_check.py RUN_DIR [--observer drone1] [--other drone2] [--half-fov-deg 46]

  blind forward camera  at every motion-capture frame the other drone's centre is more than
                        half the forward camera's field of view plus its hull's angular
                        radius off the observer's true heading: the forward camera can never
                        see it (checked from the truth, not assumed)
  seen by the rig       the observer's detector reported the other drone in >= 30 frames
                        (1 s of 30 Hz frames) of the flight
  estimated             the observer's estimator published >= 30 measured states of the
                        other drone, and their median position error against the truth (the
                        motion-capture frame nearest each state's stamp) is below 0.35 m
  avoidance has it      the observer's avoidance listed the other drone as a neighbour in
                        >= 30 of its status samples
  the control           the other drone, whose rig looks forward and left with the observer on
                        its right, never detected the observer
  no collision          the simulator counted none
  counted per frame     the observer's detector counted no refused image (refused_decode) and
                        its estimator applied frames (frames_applied > 0)
Exit status 1 when any check fails.
"""
import argparse
import glob
import math
import os
import re
import sqlite3
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import counters  # noqa: E402  (tests/lib/counters.py: the one reader of the counters line)

ap = argparse.ArgumentParser()
ap.add_argument("run_dir")
ap.add_argument("--observer", default="drone1")
ap.add_argument("--other", default="drone2")
ap.add_argument("--half-fov-deg", type=float, default=46.0, help="half the forward camera's horizontal field of view")
a = ap.parse_args()

fails = []


def check(ok, what):
    print(f"side camera: {'ok' if ok else 'FAIL'}: {what}")
    if not ok:
        fails.append(what)


dbs = sorted(glob.glob(os.path.join(a.run_dir, "db", "*.db")))
if not dbs:
    print(f"side camera: FAIL: no logger database in {a.run_dir}/db")
    sys.exit(1)
con = sqlite3.connect(dbs[-1])
obs, oth = a.observer, a.other

# Truth: the other drone's bearing from the observer's true heading, per motion-capture frame.
truth = {}
for t, d, px, py, pz, qw, qx, qy, qz in con.execute(
        "select stamp_s, drone, px, py, pz, qw, qx, qy, qz from mocap order by stamp_s"):
    truth.setdefault(t, {})[d] = ((px, py, pz), math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz)))
frames = [(t, f[obs], f[oth]) for t, f in sorted(truth.items()) if obs in f and oth in f]
radius_m = con.execute("select contact_radius_xy_m from drone where name = ?", (oth,)).fetchone()
radius_m = radius_m[0] if radius_m else 0.3
least_off_deg = math.inf
for _, (p, yaw), (q, _) in frames:
    dx, dy = q[0] - p[0], q[1] - p[1]
    bearing = math.atan2(dy, dx) - yaw
    off = abs(math.degrees(math.atan2(math.sin(bearing), math.cos(bearing))))
    # The hull's angular radius at that range: the nearest edge of the drone, not its centre.
    off -= math.degrees(math.asin(min(1.0, radius_m / max(math.hypot(dx, dy), 1e-9))))
    least_off_deg = min(least_off_deg, off)
check(len(frames) >= 300, f"{len(frames)} motion-capture frames with both drones (>= 300)")
check(least_off_deg > a.half_fov_deg,
      f"the forward camera never sees {oth}: its nearest hull edge stays {least_off_deg:.1f} deg off {obs}'s heading "
      f"(> {a.half_fov_deg:.0f})")

seen = con.execute("select count(distinct stamp_s) from detection where drone = ? and target = ?", (obs, oth)).fetchone()[0]
check(seen >= 30, f"{obs}'s detector saw {oth} in {seen} frames (>= 30)")

stamps = [t for t, _, _ in frames]


def truth_at(t):
    """The motion-capture frame nearest t: (observer, other) positions."""
    lo, hi = 0, len(stamps) - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if stamps[mid] < t:
            lo = mid + 1
        else:
            hi = mid
    k = min((i for i in (lo - 1, lo) if 0 <= i < len(stamps)), key=lambda i: abs(stamps[i] - t))
    return frames[k][1][0], frames[k][2][0]


errors = []
for t, px, py, pz in con.execute("select stamp_s, px, py, pz from relative_state where drone = ? and target = ? "
                                 "and measured = 1", (obs, oth)):
    p, q = truth_at(t)
    errors.append(math.dist((px, py, pz), (q[0] - p[0], q[1] - p[1], q[2] - p[2])))
errors.sort()
median = errors[len(errors) // 2] if errors else math.inf
check(len(errors) >= 30, f"{obs}'s estimator published {len(errors)} measured states of {oth} (>= 30)")
check(median < 0.35, f"their median position error against the truth is {median:.3f} m (< 0.35)")

listed = con.execute("select count(*) from correction where drone = ? and target = ?", (obs, oth)).fetchone()[0]
check(listed >= 30, f"{obs}'s avoidance listed {oth} as a neighbour in {listed} status samples (>= 30)")

control = con.execute("select count(*) from detection where drone = ? and target = ?", (oth, obs)).fetchone()[0]
check(control == 0, f"{oth}, with {obs} on its right and no camera there, detected it {control} times (0)")

sim_log = os.path.join(a.run_dir, "world", "sim.log")
m = re.search(r"sim_time_s=(\S+) collisions=(\d+)", open(sim_log).read() if os.path.exists(sim_log) else "")
check(bool(m) and int(m.group(2)) == 0,
      f"the simulator ended its scenario with {m.group(2) if m else 'no report of'} collisions (0)")


def counter(service, key):
    line = counters.last_in(os.path.join(a.run_dir, obs, f"{service}.log"))
    return line[2].get(key) if line else None


refused = counter("detector", "refused_decode")
applied = counter("estimator", "frames_applied")
check(refused == 0, f"{obs}'s detector refused {refused} images (0)")
check(applied is not None and applied > 0, f"{obs}'s estimator applied {applied} detection frames (> 0)")

sys.exit(1 if fails else 0)
