#!/usr/bin/env bash
# Installs what is missing, builds in Release, and runs the main job: a simulated head-on flight
# of two drones through the whole mesh on this machine (deploy/run-mesh.sh: every service a
# separate process started from deploy/compose/{world,drone}.yaml through orcamesh_launch,
# localhost discovery), then prints its result from the ground truth (deploy/flight_report.py):
# collision yes/no, minimum separation, whether each drone avoided, passed and resumed its
# pilot's velocity, the scoring core's outcome class (orcamesh_score_log on the logger's
# database) and the monitor's short report (rates, isolation). Exits non-zero if the flight
# failed. Run folder (logs, database): build/run/<utc>/.
#   bash deploy/run-main.sh [SCENARIO]      default head_on (a two-drone file in deploy/scenarios/)
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh

launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build build -j"$(nproc)"

scenario=${1:-head_on}
export ORCAMESH_MESH_RUN
ORCAMESH_MESH_RUN="$(pwd)/build/run/$(date -u +%Y%m%dT%H%M%SZ)"
echo "main: head-on flight through the mesh (scenario $scenario, about 30 s)"
echo "main: watch it live at http://${ORCAMESH_LIVEVIEW_LISTEN:-127.0.0.1:8090}/ (orcamesh_liveview, while it flies)"
mkdir -p "$ORCAMESH_MESH_RUN"
timeout -s TERM -k 5 120 bash deploy/run-mesh.sh build "$scenario" >"$ORCAMESH_MESH_RUN/run-mesh.out" 2>&1 ||
  echo "main: deploy/run-mesh.sh failed (exit $?), see $ORCAMESH_MESH_RUN/run-mesh.out"
python3 deploy/flight_report.py "$ORCAMESH_MESH_RUN" --score-log build/common/scoring/orcamesh_score_log --check
