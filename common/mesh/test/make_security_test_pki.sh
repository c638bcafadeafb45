#!/usr/bin/env bash
# The security material of security_dds_test (a CTest fixture): OUT/genuine is the
# deployment's (drone1, drone2 and the world, plus an identity whose certificate expired),
# OUT/foreign a second PKI whose CA nobody trusts, and OUT/forged a forger holding drone2's
# genuine avoidance key and certificate with permissions for drone1's command topic that the
# foreign CA signed (with the foreign CA as its permissions CA, so that its own checks pass).
set -euo pipefail
out=${1:?usage: make_security_test_pki.sh OUT_DIR}
make_pki="$(cd "$(dirname "$0")/../../.." && pwd)/deploy/security/make-pki.sh"
rm -rf "$out"
mkdir -p "$out"
bash "$make_pki" "$out/genuine" --drones drone1,drone2 \
  --identity drone9.expired --publish rt/drone9/cmd_velocity --expired >/dev/null
bash "$make_pki" "$out/foreign" --drones drone1 \
  --identity drone2.avoidance --publish rt/drone1/cmd_velocity,rt/drone2/cmd_velocity >/dev/null
f=$out/forged
mkdir -p "$f/ca" "$f/identities/drone2.avoidance"
cp "$out/genuine/ca/cert.pem" "$f/ca/cert.pem"
cp "$out/foreign/ca/cert.pem" "$f/ca/permissions_ca.pem"
cp "$out/foreign/governance.p7s" "$f/governance.p7s"
cp "$out/genuine/identities/drone2.avoidance/cert.pem" "$out/genuine/identities/drone2.avoidance/key.pem" \
  "$f/identities/drone2.avoidance/"
cp "$out/foreign/identities/drone2.avoidance/permissions.p7s" "$f/identities/drone2.avoidance/"
chmod -R go-rwx "$out"
echo "security test material in $out"
