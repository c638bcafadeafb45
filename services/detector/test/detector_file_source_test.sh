#!/usr/bin/env bash
# orcamesh_detector with --source file:VIDEO (OpenCV VideoCapture, no simulator): it reads every
# frame of a 30-frame test video at the file's own rate, publishes one Detections per frame on
# rt/drone1/detections (loopback DDS), also for the 15 frames without a tag, finds drone2's tag
# in the other 15, and exits 0 at the end of the file.
set -euo pipefail
detector=$1
make_video=$2
cfg=$3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$make_video" "$out/tags.avi" 30
domain=$(( 100 + RANDOM % 100 ))
rc=0
"$detector" --config "$cfg" --source "file:$out/tags.avi" --domain "$domain" >"$out/det.out" 2>"$out/det.err" || rc=$?
cat "$out/det.out" "$out/det.err"
fail=0
check() { # name min max value
  if [[ -n "$4" ]] && awk -v v="$4" -v lo="$2" -v hi="$3" 'BEGIN { exit !(v >= lo && v <= hi) }'; then
    echo "ok   $1 = $4 in [$2, $3]"
  else
    echo "FAIL $1 = '$4' not in [$2, $3]"; fail=1
  fi
}
field() { sed -n "s/.*[ ]$1=\([^ ]*\).*/\1/p" "$out/det.out" | head -1; }
check "exit code" 0 0 "$rc"
check "frames read" 30 30 "$(field frames_in)"
check "frames published (also the empty ones)" 30 30 "$(field published)"
check "detections (one per even frame)" 15 15 "$(field detections)"
exit $fail
