#!/usr/bin/env bash
# Installs what is missing, builds everything, and runs every test: the whole suite on the
# Release build, then the DDS-free cores again under AddressSanitizer + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh

jobs=$(nproc)
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$PWD"  # paths relative to the checkout: clones in other folders share the cache
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DORCAMESH_SANITIZE=ON \
      -DORCAMESH_CORES_ONLY=ON -DORCAMESH_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
cmake --build build-asan -j"$jobs"
ctest --test-dir build-asan -L core --output-on-failure -j"$jobs"

# Fuzz smoke (tests/fuzz/README.md): every libFuzzer harness about 10 s on its committed corpus
# (seeds and crash reproducers), in a clang build of only the harnesses and the libraries they
# link, with UBSan's cheap checks (the full set doubles the build; long runs use it).
fuzz_start=$(date +%s)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DORCAMESH_FUZZ=ON -DORCAMESH_BUILD_BENCHMARKS=OFF \
      -DORCAMESH_FUZZ_UBSAN=signed-integer-overflow,shift,integer-divide-by-zero,float-cast-overflow,bool,enum,bounds,return,unreachable,vla-bound,builtin \
      "${launcher[@]}" >/dev/null
cmake --build build-fuzz --target orcamesh_fuzzers -j"$jobs"
FUZZ_JOBS="$jobs" bash tests/fuzz/run-fuzzers.sh build-fuzz 10
echo "run-tests: fuzz stage took $(( $(date +%s) - fuzz_start )) s (build and runs)"
