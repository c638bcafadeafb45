#!/usr/bin/env python3
"""Judges each drone's control path from its services' own counters lines (not from
wall-clock rates, which a loaded machine moves): every image the detector took is detected,
the estimator applies what the detector sends, publishes one state per applied frame (and per
applied odometry sample with --states-on inputs; on odometry only while frames are missing
with frames), the avoidance decides once per state it receives and rarely on its own.

    chain_check.py RUN_DIR DRONES STATES_ON

RUN_DIR/droneK/{detector,estimator,avoidance}.log hold each service's output (the launcher's
logs). Prints one line per check ("ok: ..." or "FAIL: ..."); exit 1 if any failed.
"""
import collections
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import counters  # noqa: E402

# A second of the camera: frames that may fall between a writer's start and its reader's
# match, or after the reader stopped first at shutdown.
EDGE = 30


def main(run, drones, states_on):
    fails = 0

    def check(what, ok):
        nonlocal fails
        print(("ok: " if ok else "FAIL: ") + what)
        fails += 0 if ok else 1

    for k in range(1, drones + 1):
        d = "drone%d" % k
        got = {}
        for svc in ("detector", "estimator", "avoidance"):
            path = os.path.join(run, d, svc + ".log")
            p = counters.last_in(path) if os.path.exists(path) else None
            check("%s/%s printed its counters line" % (d, svc), p is not None and p[0] == svc and p[1] == d)
            # A key a service did not print reads as NaN: every comparison with it fails.
            got[svc] = collections.defaultdict(lambda: float("nan"), p[2] if p else {})
        det, est, avo = got["detector"], got["estimator"], got["avoidance"]
        if not all(len(x) for x in (det, est, avo)):
            continue
        taken = det["images_in"] + det["images_overwritten"]
        check("%s: the detector detected every image it took and kept up with its camera "
              "(%.0f detected of %.0f taken, %.0f arrived; >= 90 %% of arrivals)"
              % (d, det["detected"], det["images_in"], taken),
              det["detected"] == det["images_in"] - det["bad_images"] - det["skipped_stamp_ahead"]
              - det["skipped_too_old"] - det["skipped_out_of_order"] and det["detected"] >= 0.9 * taken
              and det["detected"] > 5 * EDGE)
        check("%s: every detection frame written reached the estimator (%.0f written, %.0f received)"
              % (d, det["written"], est["frames_in"]),
              est["frames_in"] >= det["written"] - EDGE and est["frames_in"] <= det["written"])
        check("%s: the estimator applied the frames it received (%.0f of %.0f; >= 95 %%)"
              % (d, est["frames_applied"], est["frames_in"]),
              est["frames_applied"] >= 0.95 * est["frames_in"])
        # Every applied frame publishes a state, or withholds it while odometry is lost (the
        # safety rule: the avoidance then hovers); a withheld state needs a lost episode.
        check("%s: one state per applied frame, or withheld while odometry was lost (%.0f states on frames, "
              "%.0f withheld in %.0f odometry losses, %.0f frames applied)"
              % (d, est["published_on_frames"], est["withheld"], est["odometry_lost_episodes"], est["frames_applied"]),
              est["published_on_frames"] + est["withheld"] >= 0.95 * est["frames_applied"]
              and est["published_on_frames"] >= 0.5 * est["frames_applied"]
              and (est["withheld"] == 0 or est["odometry_lost_episodes"] >= 1))
        if states_on == "inputs":
            check("%s: one state per applied odometry sample (%.0f states on odometry, %.0f applied)"
                  % (d, est["published_on_odometry"], est["odometry_applied"]),
                  est["published_on_odometry"] >= 0.95 * est["odometry_applied"])
        else:
            # Odometry publishes only while no frame was applied for 0.1 s (before the camera
            # stream starts, or while a loaded machine stalls the camera or the detector): the
            # estimator counts the odometry samples it applied in such gaps, and only those may
            # publish; states stay mostly on frames.
            check("%s: states on odometry only while frames were missing (%.0f on odometry, %.0f odometry applied "
                  "while frames were missing, %.0f states on frames)"
                  % (d, est["published_on_odometry"], est["odometry_applied_frames_missing"],
                     est["published_on_frames"]),
                  est["published_on_odometry"] <= est["odometry_applied_frames_missing"]
                  and est["odometry_applied_frames_missing"] <= est["odometry_applied"]
                  and est["published_on_odometry"] < est["published_on_frames"])
        states = est["published_on_frames"] + est["published_on_odometry"]
        check("%s: every state written reached the avoidance (%.0f written, %.0f received)"
              % (d, est["written"], avo["states_in"]),
              est["written"] == states and avo["states_in"] >= states - 3 * EDGE and avo["states_in"] <= states)
        check("%s: the avoidance decided once per state received (%.0f decisions on %.0f states)"
              % (d, avo["decisions_on_states"], avo["states_in"]),
              avo["decisions_on_states"] >= 0.98 * avo["states_in"])
        # Alone decisions before the first states and after the last (start-up, the world's end)
        # are what they are for; between states, only a gap of 0.15 s makes one.
        check("%s: the avoidance rarely decided on its own between states (%.0f of %.0f alone; %.0f on states; <= 3 %%)"
              % (d, avo["decisions_alone_between_states"], avo["decisions_alone"], avo["decisions_on_states"]),
              avo["decisions_alone_between_states"] <= 0.03 * avo["decisions_on_states"])
        check("%s: one command and one status written per decision (%.0f decisions, %.0f commands, %.0f statuses)"
              % (d, avo["decisions_on_states"] + avo["decisions_alone"], avo["commands_written"], avo["status_written"]),
              avo["commands_written"] == avo["decisions_on_states"] + avo["decisions_alone"]
              and avo["status_written"] == avo["commands_written"])
    return 1 if fails else 0


if __name__ == "__main__":
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], int(sys.argv[2]), sys.argv[3]))
