#!/usr/bin/env bash
# orcamesh_pilot over real DDS on loopback: a stationary pilot (no view needed) stamps its
# preferred velocity on the world's clock (the mocap stamps), like a scripted one, even when
# the simulator runs at half real time and its clock drifts away from the wall clock by
# 0.5 s per second. Samples are checked against the newest mocap stamp when they arrive.
set -euo pipefail
sim=$1
pilot=$2
peer=$3
scenario=$4  # noncooperative.yaml: drone2's pilot is stationary, drone1's straight
# A fixed DDS domain of this test (70; who uses which: tests/lib/dds_domain.sh), reproducible;
# a concurrent run of it takes the next free one of 71..79 (flock).
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 70 79
out=$(mktemp -d)
trap 'kill -9 ${sim_pid:-0} ${p1_pid:-0} ${p2_pid:-0} 2>/dev/null || true; rm -rf "$out"' EXIT

"$sim" --scenario "$scenario" --duration 0 --rate-factor 0.5 --domain "$domain" >"$out/sim.out" 2>"$out/sim.err" &
sim_pid=$!
"$pilot" --scenario "$scenario" --drone drone2 --rate 20 --domain "$domain" >"$out/p2.out" 2>"$out/p2.err" &
p2_pid=$!
"$pilot" --scenario "$scenario" --drone drone1 --rate 20 --domain "$domain" >"$out/p1.out" 2>"$out/p1.err" &
p1_pid=$!
"$peer" --pilot-drone drone2 --seconds 4 --domain "$domain" >"$out/peer2.out" 2>"$out/peer2.err" &
peer2_pid=$!
"$peer" --pilot-drone drone1 --seconds 4 --domain "$domain" >"$out/peer1.out" 2>"$out/peer1.err"
wait "$peer2_pid"
kill -INT "$sim_pid" "$p1_pid" "$p2_pid"
rc=0
for pid in "$sim_pid" "$p1_pid" "$p2_pid"; do wait "$pid" || rc=$?; done
cat "$out/peer1.out" "$out/peer2.out" "$out/p1.out" "$out/p2.out"
fail=0
source "$(dirname "$0")/../../../tests/lib/range_check.sh"
field() { sed -n "s/.* $2=\([^ ]*\).*/\1/p" "$out/$1"; }
check "exit codes of sim and pilots" 0 0 "$rc"
# 4 wall seconds at 20 Hz of the world's clock, which runs at half speed: about 40 samples each
# (a slow start or a stalled machine gives fewer; none would mean no clock).
check "stationary pilot: samples checked" 10 200 "$(field peer2.out count)"
check "straight pilot: samples checked" 10 200 "$(field peer1.out count)"
# Stamped with the newest mocap frame (100 Hz simulated, 50 Hz here) it saw: the peer's newest
# frame is at most a few frames and the transport ahead. 0.1 s is 5 frame periods at this rate;
# a wall-clock stamp would be off by 0.5 s per second of running.
check "stationary pilot: |stamp - mocap clock| (s)" 0 0.1 "$(field peer2.out max_offset_s)"
check "straight pilot: |stamp - mocap clock| (s)" 0 0.1 "$(field peer1.out max_offset_s)"
check "stationary pilot: |vx| (m/s)" 0 0 "$(field peer2.out max_vx)"
exit $fail
