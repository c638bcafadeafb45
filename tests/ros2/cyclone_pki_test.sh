#!/usr/bin/env bash
# A ROS 2 user's Cyclone DDS participant takes the mesh's DDS Security documents: an identity from
# deploy/security/make-pki.sh (CA, certificate, key, governance, permissions) with the permissions
# a ROS 2 tool gets (read every rt/ topic and ros_discovery_info, write one drone's
# preferred_velocity), loaded by Cyclone 0.10.2's built-in plugins (orcamesh_ros2_client
# --security-dir --identity), and a secured participant with its reader of every rt/ topic and
# its preferred_velocity writer is created. Cyclone refuses documents whose domain range ends
# above 230 ("Can not parse governance file", code 137), which make-pki.sh wrote until it was
# limited to 0..230. No mesh runs: the client listens 2 s alone on loopback in a domain of this
# test (README.md here, "Security", says what happens against the secured mesh).
#
#   cyclone_pki_test.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: cyclone_pki_test.sh BUILD_DIR}" && pwd)
client="$build/tests/ros2/orcamesh_ros2_client"
[ -x "$client" ] || { echo "FAIL: $client is not built"; exit 1; }
source "$root/tests/lib/dds_domain.sh"
dds_domain_take 215 219
mkdir -p "$build/Testing"
run=$(mktemp -d "$build/Testing/ros2_pki.XXXXXX")
fails=0
bash "$root/deploy/security/make-pki.sh" "$run/pki" --drones drone1 --identity ros2.drone1_teleop \
  --publish rt/drone1/preferred_velocity --subscribe 'rt/*,ros_discovery_info' >"$run/pki.out" 2>&1 ||
  { echo "FAIL: make-pki.sh: $(tail -1 "$run/pki.out")"; exit 1; }
"$client" --domain "$domain" --drones drone1 --pilot-drone drone1 --image-width 640 --image-height 360 --hfov-deg 92 \
  --max-speed 1 --expect-alone 2 --security-dir "$run/pki" --identity ros2.drone1_teleop --cyclone-trace "$run/cyclone.trace" \
  >"$run/client.out" 2>&1
rc=$?
cat "$run/client.out"
if [ "$rc" -ne 0 ]; then
  echo "FAIL: the secured Cyclone client exited with $rc: $(grep -o 'Can not parse [a-z]* file\|Error occurred[^(]*' "$run/cyclone.trace" | head -1)"
  fails=$((fails + 1))
fi
# The trace shows the documents Cyclone was given.
grep -q "Domain/Security/AccessControl/Governance/#text: file:$run/pki/governance.p7s" "$run/cyclone.trace" ||
  { echo "FAIL: Cyclone's trace does not show the governance it was given"; fails=$((fails + 1)); }
[ "$fails" = 0 ] && rm -rf "$run" && echo "PASS" && exit 0
echo "FAIL ($fails), run folder kept: $run"
exit 1
