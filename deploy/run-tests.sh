#!/usr/bin/env bash
# Installs what is missing, builds everything, and runs every test: the whole suite on the
# Release build, then the DDS-free cores again under AddressSanitizer + UBSan, then the mesh
# layer and the services under them too, with one whole flight.
set -euo pipefail
cd "$(dirname "$0")/.."

# Each stage's wall time goes to the log, so a run that nears CI's 30-minute budget shows where.
start=$SECONDS
stage() {
  local name=$1; shift
  local t0=$SECONDS
  "$@"
  echo "run-tests: ${name} took $((SECONDS - t0)) s (total $((SECONDS - start)) s)"
}

stage install-deps bash deploy/install-deps.sh

jobs=$(nproc)
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD"  # paths relative to the checkout: clones in other folders share the cache
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
stage release-build cmake --build build -j"$jobs"
stage release-tests ctest --test-dir build --output-on-failure -j"$jobs"

# -O1 with line tables (ASan's advice): readable reports, and about half the compile time of
# -O2 -g (25.5 s -> 14.0 s for common/world/src/renderer.cpp here), which keeps CI in budget.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
      -DORCAMESH_SANITIZE=ON -DORCAMESH_CORES_ONLY=ON -DORCAMESH_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
stage sanitized-cores-build cmake --build build-asan -j"$jobs"
stage sanitized-cores-tests ctest --test-dir build-asan -L core --output-on-failure -j"$jobs"

# Then the mesh layer and the services under the same sanitizers, in the same folder (the cores
# above are not rebuilt; the DDS layer and the services build at -O0, see CMakeLists.txt): their
# own tests (label mesh: DDS between processes, every service's hostile-input test) and one
# whole head-on flight through every service (label sanitized). Each program carries the
# sanitizers' options (common/cmake/sanitizer_defaults.cpp): a finding ends it non-zero.
cmake -S . -B build-asan -DORCAMESH_CORES_ONLY=OFF >/dev/null
stage sanitized-mesh-build cmake --build build-asan -j"$jobs"
stage sanitized-mesh-tests ctest --test-dir build-asan -L mesh --output-on-failure -j"$jobs"

# Fuzzing: the main suite above replays every libFuzzer harness's committed corpus (seeds and
# the reproducers of the bugs fuzzing found; label fuzz). Mutation runs need the clang build
# (tests/fuzz/README.md: tests/fuzz/run-fuzzers.sh), whose cold build (~6 min on 2 cores) does
# not fit this run's budget.
