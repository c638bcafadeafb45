#!/usr/bin/env bash
# Installs every Debian 12 package orcamesh needs to build, test, deploy and plot.
# Idempotent: when everything is present it prints nothing and exits 0.
# Works as root or, for another user, through sudo. --fuzz also installs clang and its
# libFuzzer runtime, for the mutation runs of tests/fuzz (CI replays the corpus with GCC).
# slurmctld, slurmd and munge serve deploy/slurm/ (experiment batches as a Slurm array) and its
# test, which starts daemons of its own (tests/slurm/); none is configured or started here.
# civetweb (the server binary) is there because libcivetweb-dev's CMake package checks that
# /usr/bin/civetweb exists: without it find_package(civetweb) fails at configure time.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache git
  libeigen3-dev libopencv-dev libapriltag-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  libyaml-cpp-dev libcli11-dev libspdlog-dev nlohmann-json3-dev libsqlite3-dev sqlite3
  libgtest-dev libgmock-dev libbenchmark-dev
  libsdl2-dev
  libcivetweb-dev civetweb chromium
  iproute2 iputils-ping procps psmisc nftables
  docker-compose
  python3 python3-matplotlib python3-numpy python3-yaml
  slurmctld slurmd slurm-client munge
)

[ "${1:-}" = --fuzz ] && packages+=(clang libclang-rt-14-dev)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install-deps: missing packages (${missing[*]}) and neither root nor sudo available" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
export NEEDRESTART_MODE=a
log=$(mktemp)
if ! { "${as_root[@]}" apt-get update -qq && \
       "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive NEEDRESTART_MODE=a \
         apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  cat "$log" >&2
  echo "install-deps: apt-get failed (log above)" >&2
  rm -f "$log"
  exit 1
fi
rm -f "$log"
