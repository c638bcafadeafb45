#!/usr/bin/env bash
# Rewrites the seed corpus tests/fuzz/corpus/<harness>/ from real files and samples:
#   messages: fuzz_make_wire_seeds (the mesh tests' samples and wire-encoded core values)
#   YAML and compose: the project's own scenario, experiment, mesh and compose files
#   env files and compose values: small hand-written examples of what compose documents
#
#   tests/fuzz/make-seeds.sh BUILD_DIR      (any build: it has the target fuzz_make_wire_seeds)
#
# Only seed_* files and the *.cdr message seeds are rewritten; crash reproducers committed
# next to them (crash-*, named after the bug) are kept.
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
build=$(cd "$1" && pwd)
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
corpus=$here/corpus

messages=(fuzz_image fuzz_camera_info fuzz_odometry fuzz_twist_stamped fuzz_detections fuzz_relative_states
          fuzz_avoidance_status fuzz_mocap_frame fuzz_mesh_stats)
for h in "${messages[@]}"; do
  mkdir -p "$corpus/$h"
  find "$corpus/$h" -maxdepth 1 -name '*.cdr' ! -name 'crash-*' -delete
done
"$build/tests/fuzz/fuzz_make_wire_seeds" "$corpus"

# copy HARNESS FILE...: each file as seed_<its name>
copy() {
  local h=$1
  shift
  mkdir -p "$corpus/$h"
  rm -f "$corpus/$h"/seed_*
  for f in "$@"; do cp "$f" "$corpus/$h/seed_$(basename "$f")"; done
}
# text HARNESS NAME TEXT: one hand-written seed
text() {
  mkdir -p "$corpus/$1"
  printf '%s' "$3" >"$corpus/$1/seed_$2"
}

scenarios=("$root"/deploy/scenarios/*.yaml "$root"/deploy/scenarios/experiments/*.scenario.yaml)
copy fuzz_scenario "${scenarios[@]}"
copy fuzz_drone_setup "${scenarios[@]}"
experiments=()
for f in "$root"/deploy/scenarios/experiments/*.yaml; do
  case $f in *.scenario.yaml) ;; *) experiments+=("$f") ;; esac
done
copy fuzz_experiment "${experiments[@]}"
copy fuzz_delivery "${experiments[@]}"
text fuzz_delivery section $'image: {latency_s: 0.0012, jitter_s: 0.0004}\ndetect_s: 0.00165\ndetections: {latency_s: 0.0001, jitter_s: 0.0001}\nstates: {latency_s: 0.0001, jitter_s: 0.0001}\ncommand: {latency_s: 0.0001, jitter_s: 0.0001}\nodometry: {latency_s: 0.0003, jitter_s: 0.0003}\npreferred: {latency_s: 0.0005, jitter_s: 0.0005}\n'
copy fuzz_mesh_config "$root"/deploy/mesh/*.yaml
copy fuzz_compose "$root"/deploy/compose/*.yaml

copy fuzz_env_file
text fuzz_env_file plain $'# mesh of one host\nDRONE=drone1\nDOMAIN=7\n\nEMPTY=\n'
text fuzz_env_file quoted $'DRONE="drone2"\nARGS=\'--rate 30\'\n  INDENTED = x\r\nURL=http://a/b?c=d#e\n'

copy fuzz_interpolate
text fuzz_interpolate braces '${DRONE:-drone1}/camera ${UNSET-x} $$HOME ${DRONE}'
text fuzz_interpolate error '${UNSET:?the drone must be set} ${EMPTY?x}'
text fuzz_interpolate command $'orcamesh_sim --scenario "/etc/orcamesh/a b.yaml" --drone \'$DRONE\' \\\n --rate\\ 30'
text fuzz_interpolate duration '1m30s500ms'
text fuzz_interpolate restart 'on-failure:3'
text fuzz_interpolate mapping '/etc/orcamesh=deploy'
echo "make-seeds: $(find "$corpus" -type f | wc -l) seeds in $corpus"
