#!/usr/bin/env bash
# deploy/security/make-pki.sh --group GID: the containers' user (the image's orcamesh, uid and
# gid 10001; here any uid with that gid) reads what a service reads and starts a secured
# participant with it; it cannot read the CA's key; a user outside the group cannot read an
# identity's key and its service refuses to start, naming the file; a run without --group takes
# the group's access away again. Needs root (setpriv to other users): exits 77 (skipped) else.
# Usage: pki_group_test.sh REPO_ROOT ORCAMESH_AVOIDANCE
set -uo pipefail
root=${1:?usage: pki_group_test.sh REPO_ROOT ORCAMESH_AVOIDANCE}
avoidance=${2:?usage: pki_group_test.sh REPO_ROOT ORCAMESH_AVOIDANCE}
[ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root (runs commands as uid 10001 and 10002)"; exit 77; }
source "$root/tests/lib/dds_domain.sh"
dds_domain_take 80 89
source "$root/tests/lib/check_cmd.sh"
tmp=$(mktemp -d)
chmod 755 "$tmp"
trap 'rm -rf "$tmp"' EXIT
pki=$tmp/pki
as() {  # as UID GID CMD...: the command as that user and group only, no capability
  local u=$1 g=$2
  shift 2
  setpriv --reuid="$u" --regid="$g" --clear-groups --inh-caps=-all --bounding-set=-all -- "$@"
}
readable() { as "$1" "$2" head -c1 "$3" >/dev/null 2>&1; }
unreadable() { ! readable "$@"; }

bash "$root/deploy/security/make-pki.sh" "$pki" --drones drone1 --group 10001 >"$tmp/pki.out" 2>&1
check "make-pki.sh --group 10001 succeeds" [ $? -eq 0 ]
for f in ca/cert.pem governance.p7s identities/drone1.avoidance/key.pem identities/drone1.avoidance/cert.pem \
         identities/drone1.avoidance/permissions.p7s; do
  check "uid 10001 (gid 10001) reads $f" readable 10001 10001 "$pki/$f"
done
check "uid 10001 (gid 10001) cannot read the CA's key" unreadable 10001 10001 "$pki/ca/key.pem"
check "uid 10002 (gid 10002) cannot read drone1.avoidance's key" \
  unreadable 10002 10002 "$pki/identities/drone1.avoidance/key.pem"
check "private keys stay unreadable by others (no o+r anywhere)" [ -z "$(find "$pki" -perm -o=r)" ]

# A secured service started as the containers' user: DDS Security loads its identity and
# permissions, the service runs and stops cleanly.
run_as() {  # run_as UID GID OUT: the avoidance for 3 s, then SIGTERM; its exit code
  setpriv --reuid="$1" --regid="$2" --clear-groups --inh-caps=-all --bounding-set=-all -- "$avoidance" --scenario "$root/deploy/scenarios/head_on.yaml" --drone drone1 --domain "$domain" \
    --security "$pki" --qos-file "$root/deploy/qos/orcamesh_qos.xml" >"$3.out" 2>"$3.err" &
  local pid=$!  # setpriv execs the service: this is its pid
  sleep 3
  kill -TERM "$pid" 2>/dev/null
  wait "$pid"
}
run_as 10001 10001 "$tmp/ok"
rc=$?
check "the avoidance as uid 10001 with the material: exit 0 (rc $rc)" [ "$rc" -eq 0 ]
check "... and its counters line" grep -q "^counters avoidance drone1:" "$tmp/ok.out"
check "... secured (no INSECURE warning)" bash -c "! grep -q INSECURE '$tmp/ok.err'"
run_as 10002 10002 "$tmp/outsider"
rc=$?
check "the avoidance as uid 10002 (not in the group) refuses to start (rc $rc)" [ "$rc" -ne 0 ]
check "... naming the file it cannot read and the user" grep -q "ca/cert.pem. is not readable.*uid 10002" "$tmp/outsider.err"

# A run without --group takes the group's access away (the documented rule: give it each time).
bash "$root/deploy/security/make-pki.sh" "$pki" --drones drone1 >/dev/null 2>&1
check "after a run without --group, uid 10001 cannot read drone1.avoidance's key" \
  unreadable 10001 10001 "$pki/identities/drone1.avoidance/key.pem"

[ "$fails" -eq 0 ] && echo "pki group: all passed" || { echo "pki group: $fails failed"; cat "$tmp"/*.err 2>/dev/null | tail -20; }
[ "$fails" -eq 0 ]
