#!/usr/bin/env bash
# orcamesh_sim over real DDS on loopback (the mesh's localhost mode): a drone-side peer gets
# drone1's images, camera info and odometry and the world's mocap at their rates (from the
# samples' own stamps), its cmd_velocity moves drone1, drone1's orcamesh_pilot (watching
# rt/world/mocap) publishes the scenario's preferred velocity, and SIGINT stops both cleanly.
set -euo pipefail
sim=$1
peer=$2
scenario=$3
pilot=$4
# A fixed DDS domain of this test (60; who uses which: tests/lib/dds_domain.sh), so every run
# is reproducible. A concurrent run of this test (another build dir, another user) holds the
# lock of 60 and takes the next free one of 61..69 instead of talking to it.
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 60 69
out=$(mktemp -d)
trap 'kill -9 ${sim_pid:-0} ${pilot_pid:-0} 2>/dev/null || true; rm -rf "$out"' EXIT

"$sim" --scenario "$scenario" --duration 0 --domain "$domain" >"$out/sim.out" 2>"$out/sim.err" &
sim_pid=$!
"$pilot" --scenario "$scenario" --drone drone1 --rate 20 --domain "$domain" >"$out/pilot.out" 2>"$out/pilot.err" &
pilot_pid=$!
"$peer" --seconds 4 --domain "$domain" >"$out/peer.out" 2>"$out/peer.err"
kill -INT "$sim_pid" "$pilot_pid"
sim_rc=0
wait "$sim_pid" || sim_rc=$?
pilot_rc=0
wait "$pilot_pid" || pilot_rc=$?
cat "$out/peer.out"
cat "$out/sim.out"
fail=0
source "$(dirname "$0")/../../../tests/lib/range_check.sh"
field() { grep "^$1 " "$out/peer.out" | sed -n "s/.*$2=\([^ ]*\).*/\1/p"; }
check "sim exit code" 0 0 "$sim_rc"
check "deadline hovers counted by the sim" 1 100000 "$(sed -n 's/.*deadline_hovers=\([^ ]*\).*/\1/p' "$out/sim.out")"
check "pilot exit code" 0 0 "$pilot_rc"
check "image rate (Hz, stamps)" 28.5 31.5 "$(field image rate_hz)"
check "image count" 60 100000 "$(field image count)"
check "image stamp gaps off the 1/30 s grid (s)" 0 0.002 "$(field image worst_gap_error_s)"
# camera_info is latched (status QoS) and sent with every 30th frame, with that frame's stamp:
# about once a second, and its stamps 1 s apart exactly.
check "camera_info rate (Hz, stamps)" 0.9 1.1 "$(field camera_info rate_hz)"
frames=$(field image count)
check "camera_info count (one per 30 of the $frames frames)" $((frames / 30 - 1)) $((frames / 30 + 2)) "$(field camera_info count)"
check "camera_info stamp gaps off the 1 s grid (s)" 0 0.002 "$(field camera_info worst_gap_error_s)"
check "odometry rate (Hz, stamps)" 57 63 "$(field odometry rate_hz)"
check "odometry stamp gaps off the 1/60 s grid (s)" 0 0.002 "$(field odometry worst_gap_error_s)"
check "mocap rate (Hz, stamps)" 95 105 "$(field mocap rate_hz)"
check "mocap stamp gaps off the 1/100 s grid (s)" 0 0.002 "$(field mocap worst_gap_error_s)"
check "mocap samples the sim dropped (each kept through a sensor-thread stall of 320 ms)" 0 0 \
  "$(sed -n 's/.*mocap_dropped=\([^ ]*\).*/\1/p' "$out/sim.out")"
dx=$(sed -n 's/.*drone1_dx=\([^ ]*\).*/\1/p' "$out/peer.out")
check "drone1 moved forward under cmd_velocity (m)" 0.5 3.5 "$dx"
check "preferred_velocity rate (Hz, stamps)" 15 25 "$(field preferred_velocity rate_hz)"
# head_on.yaml: drone1's operator pushes +x at 0.7 m/s (jitter 0.05 m/s) once started.
check "preferred vx of drone1's pilot (m/s)" 0.45 0.95 "$(sed -n 's/^preferred_vx=\([^ ]*\).*/\1/p' "$out/peer.out")"
# Commands stopped: the vehicle hovers (the world's 0.5 s timeout and the reader deadline).
# (not exactly 0: hovering on its own biased velocity estimate, in gusts, it drifts a little)
check "drone1 speed 3 s after its commands stopped (m/s)" 0 0.15 "$(sed -n 's/.*drone1_speed_after_stop=\([^ ]*\).*/\1/p' "$out/peer.out")"
grep -q "image_size=640x360" "$out/peer.out" && echo "ok   image 640x360" || { echo "FAIL image size"; fail=1; }
exit $fail
