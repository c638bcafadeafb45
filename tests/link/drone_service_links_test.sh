#!/usr/bin/env bash
# No drone service links the trial runner, scoring or the world's renderer/simulator, and no
# world service (sim, pilot, logger) links the trial runner (see CMakeLists.txt beside this file
# for why both the link graph and the symbols are checked).
#   drone_service_links_test.sh KIND NAME LINKS_FILE BINARY [KIND NAME LINKS_FILE BINARY ...]
#   KIND: drone | world
set -uo pipefail
fails=0
check() {  # what, then the command that must succeed
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
no_match() { ! grep -Eq "$1" "$2"; }
while [ $# -ge 4 ]; do
  kind=$1 name=$2 links=$3 bin=$4
  shift 4
  syms=$(mktemp)
  nm -C --defined-only "$bin" >"$syms" || { echo "FAIL: nm $bin"; fails=$((fails + 1)); continue; }
  if [ "$kind" = world ]; then
    forbidden=$(grep -Ex 'orcamesh_(trial|trial_logs|drone)' "$links" | tr '\n' ' ')
    check "$name: CMake links neither the trial runner nor the on-board setup [${forbidden:-none}]" test -z "$forbidden"
    check "$name: no symbol of orcamesh::trial:: in the binary" no_match 'orcamesh::trial::' "$syms"
    rm -f "$syms"
    continue
  fi
  # 1. CMake's link graph.
  forbidden=$(grep -Ex 'orcamesh_(trial|trial_logs|scoring|scoring_db|world)' "$links" | tr '\n' ' ')
  check "$name: CMake links none of trial, scoring, world (renderer/dynamics) [${forbidden:-none}]" \
    test -z "$forbidden"
  check "$name: CMake links orcamesh_drone" grep -qx orcamesh_drone "$links"
  # 2. What is in the binary.
  check "$name: no symbol of orcamesh::trial:: or orcamesh::scoring:: in the binary" \
    no_match 'orcamesh::(trial|scoring)::' "$syms"
  check "$name: no renderer, simulator or pilot (orcamesh::world::Renderer/World/Pilot) in the binary" \
    no_match 'orcamesh::world::(Renderer|World|Pilot)\b' "$syms"
  check "$name: orcamesh::drone::load_drone_setup is linked in (the check sees the on-board setup)" \
    grep -q 'orcamesh::drone::load_drone_setup' "$syms"
  rm -f "$syms"
  check "$name: ldd shows no orcamesh shared library (the libraries are static)" \
    bash -c "! ldd '$bin' | grep -q liborcamesh_"
done
[ "$fails" -eq 0 ] && echo "service links: all passed"
[ "$fails" -eq 0 ]
