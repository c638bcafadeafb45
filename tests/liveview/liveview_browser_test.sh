#!/usr/bin/env bash
# The live view in a browser during a flight: the head-on flight of two drones through the whole
# mesh on this host (deploy/run-mesh.sh: every service from deploy/compose/{world,drone}.yaml
# through orcamesh_launch, the live view among the world's; DDS Security as deployed, a DDS domain
# and ports of this run only), and headless Chromium on the page (browser_check.py, DevTools
# protocol over a pipe). Checks:
#   - the page loads with no console message, exception or failed load, and counts no error;
#   - it shows drone1 and drone2 with their motion-capture positions;
#   - it updates: two snapshots of it differ;
#   - its mesh panel is drawn;
#   - the live view ran secured as world.liveview, refused no sample of the flight
#     (rejected_samples=0 on its counters line), served a WebSocket client and stopped cleanly;
#   - the flight itself succeeded (run-mesh.sh's exit) and no process of the run is left.
# The screenshot stays in BUILD_DIR/Testing/liveview_head_on.png (a test artefact, kept whether
# the test passes or not). The run folder is removed when the test passes.
#
#   liveview_browser_test.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: liveview_browser_test.sh BUILD_DIR}" && pwd)
for exe in detector/orcamesh_detector estimator/orcamesh_estimator avoidance/orcamesh_avoidance sim/orcamesh_sim \
           pilot/orcamesh_pilot monitor/orcamesh_monitor groundtruth_logger/orcamesh_groundtruth_logger \
           liveview/orcamesh_liveview; do
  [ -x "$build/services/$exe" ] || { echo "FAIL: $build/services/$exe is not built"; exit 1; }
done
command -v chromium >/dev/null || { echo "FAIL: chromium is not installed (deploy/install-deps.sh installs it)"; exit 1; }
source "$root/tests/lib/leftovers.sh"

mkdir -p "$build/Testing"
run=$(mktemp -d "$build/Testing/liveview_browser.XXXXXX")
screenshot="$build/Testing/liveview_head_on.png"
rm -f "$screenshot"
# A domain of this run only (held, tests/lib/dds_domain.sh), its discovery-server port, and a
# page port of this run.
source "$root/tests/lib/dds_domain.sh"
dds_domain_take 180 214
port=$((40000 + $$ % 20000))
export ORCAMESH_MESH_RUN=$run ORCAMESH_DOMAIN=$domain ORCAMESH_DISCOVERY_PORT=$((20000 + domain))
export ORCAMESH_LIVEVIEW_LISTEN=127.0.0.1:$port
url=http://$ORCAMESH_LIVEVIEW_LISTEN/
echo "liveview: run folder $run, DDS domain $domain, page $url"

# Bounded: the scenario is 20 s of simulated time (about 30 s with the start); the mesh is stopped
# after 100 s whatever happens (a loaded machine slows the simulator down).
timeout -s TERM -k 5 100 bash "$root/deploy/run-mesh.sh" "$build" head_on >"$run/run-mesh.out" 2>&1 &
mesh_pid=$!

fails=0
# The browser starts at once, beside the mesh (Chromium's start-up takes long on a loaded
# machine, and the flight lasts about 30 s); it loads the page as soon as it is served.
python3 "$here/browser_check.py" "$url" --drones drone1,drone2 --screenshot "$screenshot" --wait 40 \
  >"$run/browser_check.out" 2>&1 &
browser_pid=$!
# The page answers once the world's launcher has started the live view (bounded: 40 s).
for _ in $(seq 1 160); do
  curl -sf -o /dev/null "${url}state.json" && break
  sleep 0.25
done
if curl -sf -o "$run/index.html" "$url"; then
  echo "ok: the live view serves its page at $url"
  # Nothing but the page's own files is served: any other path is 404.
  code=$(curl -s -o /dev/null -w '%{http_code}' "${url}etc/passwd")
  [ "$code" = 404 ] && echo "ok: an unknown path is 404" || { echo "FAIL: an unknown path answered $code"; fails=$((fails + 1)); }
else
  echo "FAIL: the live view did not serve $url within 40 s"
  fails=$((fails + 1))
fi
wait "$browser_pid" || fails=$((fails + 1))
cat "$run/browser_check.out"

wait "$mesh_pid"
mesh_rc=$?
cat "$run/run-mesh.out"
if [ "$mesh_rc" -ne 0 ]; then
  echo "FAIL: run-mesh.sh exited with $mesh_rc"
  fails=$((fails + 1))
fi
grep -q "live view at $url" "$run/run-mesh.out" && echo "ok: run-mesh.sh prints the page's address" ||
  { echo "FAIL: run-mesh.sh does not print the page's address $url"; fails=$((fails + 1)); }

log="$run/world/liveview.log"
get() { python3 "$root/tests/lib/counters.py" --get "$1" "$log" 2>/dev/null; }
rejected=$(get rejected_samples)
clients=$(get websocket_clients)
if [ -z "$rejected" ]; then
  echo "FAIL: the live view printed no counters line (no clean stop): see $log"
  fails=$((fails + 1))
else
  grep "^counters liveview" "$log"
  [ "${rejected%.*}" = 0 ] && echo "ok: the live view refused no sample of the flight" ||
    { echo "FAIL: the live view refused $rejected samples of a genuine flight"; fails=$((fails + 1)); }
  [ "${clients%.*}" -ge 1 ] 2>/dev/null && echo "ok: the live view served $clients WebSocket client(s)" ||
    { echo "FAIL: the live view served no WebSocket client"; fails=$((fails + 1)); }
fi
if [ "${ORCAMESH_INSECURE:-0}" != 1 ]; then
  grep -q "DDS Security on, identity 'world.liveview'" "$log" && echo "ok: the live view ran with DDS Security as world.liveview" ||
    { echo "FAIL: the live view did not run with DDS Security as world.liveview"; fails=$((fails + 1)); }
fi

no_process_left "$run" "$build" "$domain" || fails=$((fails + 1))
[ -s "$screenshot" ] && echo "screenshot kept: $screenshot"
finish_run "$run" "liveview browser" "$fails"
