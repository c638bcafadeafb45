# DDS Security for a test run or a local flight, as deployments have it (deploy/security/).
# Source from bash, then:
#
#   orcamesh_security_for_run DIR drone1 drone2 ...
#
# makes DIR with deploy/security/make-pki.sh for these drones (every service, pilot and world
# process of them), exports ORCAMESH_SECURITY_DIR=DIR (read by every orcamesh process), and
# sets ORCAMESH_SECURITY_LAUNCH_ARGS: the orcamesh_launch arguments that put DIR where the
# compose files have it (/run/secrets/orcamesh). With ORCAMESH_INSECURE=1 in the environment
# the run is insecure on purpose: nothing is made, the arguments are empty, and every process
# says so when it starts. ORCAMESH_SECURITY_PROTECTION=sign makes every topic signed only (the
# benches' middle setting; default encrypt: commands and estimates encrypted).
ORCAMESH_SECURITY_LAUNCH_ARGS=""

orcamesh_security_for_run() {
  local dir=$1
  shift
  if [ "${ORCAMESH_INSECURE:-0}" = 1 ]; then
    echo "security: ORCAMESH_INSECURE=1: this run has no DDS Security" >&2
    return 0
  fi
  local repo drones
  repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
  drones=$(IFS=,; echo "$*")
  bash "$repo/deploy/security/make-pki.sh" "$dir" --drones "$drones" \
    --protection "${ORCAMESH_SECURITY_PROTECTION:-encrypt}" >/dev/null || {
    echo "FAIL: deploy/security/make-pki.sh $dir --drones $drones" >&2
    return 1
  }
  export ORCAMESH_SECURITY_DIR
  ORCAMESH_SECURITY_DIR=$(cd "$dir" && pwd)
  ORCAMESH_SECURITY_LAUNCH_ARGS="--map /run/secrets/orcamesh=$ORCAMESH_SECURITY_DIR"
}
