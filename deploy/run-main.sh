#!/usr/bin/env bash
# Installs what is missing, builds in Release, and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh

launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build build -j"$(nproc)"

# Until the mesh runs end to end, the main job is the ORCA Sphere scenario.
exec build/common/orca/orca_sphere "$@"
