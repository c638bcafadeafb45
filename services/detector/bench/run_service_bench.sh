#!/usr/bin/env bash
# Detector per-frame time through the service path vs bare AprilTag on the same sim frames:
#   bash services/detector/bench/run_service_bench.sh BUILD_DIR [SECONDS] [SCENARIO]
# Starts orcamesh_sim and orcamesh_detector (drone1, parameters from the same SCENARIO) on a
# loopback domain of its own (tests/lib/dds_domain.sh), runs detector_service_bench, stops both with SIGINT.
set -euo pipefail
build=$1
seconds=${2:-10}
here=$(cd "$(dirname "$0")" && pwd)
scenario=${3:-$here/../../estimator/test/hover_pair.yaml}
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 180 214
# The detector's own time is measured here; what DDS Security adds is bench_scale's figure.
export ORCAMESH_INSECURE=1
trap 'kill -9 ${sim_pid:-0} ${det_pid:-0} 2>/dev/null || true' EXIT
"$build/services/sim/orcamesh_sim" --scenario "$scenario" --duration 0 --domain "$domain" >/dev/null &
sim_pid=$!
"$build/services/detector/orcamesh_detector" --scenario "$scenario" --drone drone1 --domain "$domain" &
det_pid=$!
"$build/services/detector/detector_service_bench" --seconds "$seconds" --domain "$domain" --drone drone1
kill -INT "$det_pid" "$sim_pid"
wait "$det_pid" "$sim_pid" || true
