#!/usr/bin/env bash
# orcamesh_detector with --source file:VIDEO (OpenCV VideoCapture, no simulator): it reads every
# frame of a 30-frame test video at the file's own rate, publishes one Detections per frame on
# rt/drone1/detections (loopback DDS), also for the 15 frames without a tag, finds drone2's tag
# in the other 15, and exits 0 at the end of the file. Its parameters (camera intrinsics, tag
# map) come from the scenario file, as for the simulated camera; a --config with anything but
# the mesh: section, and a missing --scenario, are refused.
set -euo pipefail
detector=$1
make_video=$2
scenario=$3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$make_video" "$out/tags.avi" 30
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 180 214
rc=0
"$detector" --scenario "$scenario" --drone drone1 --source "file:$out/tags.avi" --domain "$domain" \
  >"$out/det.out" 2>"$out/det.err" || rc=$?
cat "$out/det.out" "$out/det.err"
# A player the machine stalls (SIGSTOP for 0.4 s, about 1 s into a 3 s video, so a slow start-up
# still stalls it while it plays): the frames it plays
# late are restamped to now and counted, not dropped as too old.
"$make_video" "$out/long.avi" 90
stall_rc=0
"$detector" --scenario "$scenario" --drone drone1 --source "file:$out/long.avi" --domain "$domain" \
  >"$out/stall.out" 2>"$out/stall.err" &
det_pid=$!
for _ in $(seq 200); do grep -q "up (" "$out/stall.err" 2>/dev/null && break; sleep 0.05; done
sleep 1.0
kill -STOP "$det_pid"
sleep 0.4
kill -CONT "$det_pid"
wait "$det_pid" || stall_rc=$?
cat "$out/stall.out"
# Refusals (they exit before any DDS participant is made).
printf 'mesh:\n  drone: drone1\ndetector:\n  decimate: 2.0\n' >"$out/old.yaml"
old_rc=0
"$detector" --scenario "$scenario" --config "$out/old.yaml" --source "file:$out/tags.avi" --domain "$domain" \
  >/dev/null 2>"$out/old.err" || old_rc=$?
cat "$out/old.err"
none_rc=0
"$detector" --drone drone1 --source "file:$out/tags.avi" --domain "$domain" >/dev/null 2>"$out/none.err" || none_rc=$?
cat "$out/none.err"
fail=0
source "$(dirname "$0")/../../../tests/lib/range_check.sh"
field() { python3 "$(dirname "$0")/../../../tests/lib/counters.py" --get "$1" "$out/det.out"; }
check "exit code" 0 0 "$rc"
check "frames read" 30 30 "$(field images_in)"
check "frames published (also the empty ones)" 30 30 "$(field written)"
check "detections (one per even frame)" 15 15 "$(field detections)"
stalled() { python3 "$(dirname "$0")/../../../tests/lib/counters.py" --get "$1" "$out/stall.out"; }
check "stalled player: exit code" 0 0 "$stall_rc"
check "stalled player: frames published" 90 90 "$(stalled written)"
check "stalled player: frames dropped as too old" 0 0 "$(stalled skipped_too_old)"
check "stalled player: late frames restamped" 1 90 "$(stalled file_late_restamps)"
check "exit code with a detector: section in --config" 1 1 "$old_rc"
grep -q "detector" "$out/old.err" && echo "ok   ... and the message names the key" \
  || { echo "FAIL the refusal does not name the detector key"; fail=1; }
check "exit code without --scenario (CLI11: required option)" 100 110 "$none_rc"
grep -q -- "--scenario" "$out/none.err" && echo "ok   ... and the message names --scenario" \
  || { echo "FAIL the refusal does not name --scenario"; fail=1; }
exit $fail
