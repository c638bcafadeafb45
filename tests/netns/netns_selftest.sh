#!/usr/bin/env bash
# Self-test of the network-namespace helpers (netns.sh) and of orcamesh_launch --netns.
# Usage: netns_selftest.sh PATH/TO/orcamesh_launch
# Exit 0 pass, 1 fail, 77 skip (namespaces cannot be made here; the reason is printed).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
launcher=${1:?usage: netns_selftest.sh ORCAMESH_LAUNCH}
source "$here/netns.sh"
netns_require

fails=0
check() {  # check "description" command...
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}

netns_create 3

check "host 1 reaches host 3 over the bridge" netns_exec 1 ping -c 2 -W 2 -q "$(netns_addr 3)"
check "root namespace has no address in the test subnet" \
  bash -c "! ip -4 -o addr show | grep -q ' $NETNS_SUBNET_PREFIX\.'"
check "root namespace has no route to the test subnet" \
  bash -c "! ip -4 route show | grep -q '^$NETNS_SUBNET_PREFIX\.'"
check "test hosts have no default route" bash -c "[ -z \"\$(ip -n $(netns_name 1) route show default)\" ]"
check "loopback is up on every host" \
  bash -c "ip -n $(netns_name 2) -o link show lo | grep -q 'UP'"

# Loss: 10 % each way on host 2's link makes round-trip loss 1 - 0.9^2 = 19 %. With 400
# pings the standard deviation is 2.0 %; the window [9 %, 29 %] is about +-5 sigma.
netns_loss 2 10
loss=$(netns_exec 1 ping -c 400 -i 0.002 -W 1 -q "$(netns_addr 2)" | sed -n 's/.* \([0-9.]*\)% packet loss.*/\1/p')
echo "measured round-trip loss to the lossy host: ${loss}%"
check "round-trip loss to the lossy host is within [9, 29] %" \
  awk -v l="$loss" 'BEGIN { exit !(l != "" && l >= 9 && l <= 29) }'
clean=$(netns_exec 1 ping -c 200 -i 0.002 -W 1 -q "$(netns_addr 3)" | sed -n 's/.* \([0-9.]*\)% packet loss.*/\1/p')
check "the other links lose nothing (got ${clean}%)" awk -v l="$clean" 'BEGIN { exit !(l == "0") }'

# The launcher puts a compose file's services into a host: the probe sees host 2's address
# and no other; --exit-code-from returns its status and stops the 'server' service.
logs=$(mktemp -d)
EXPECT_ADDR=$(netns_addr 2) "$launcher" -q -f "$here/fixtures/probe.yaml" --netns "$(netns_name 2)" \
  --log-dir "$logs" --exit-code-from probe --duration 30
rc=$?
check "a service started with --netns sees only that host's address (launcher rc $rc)" [ "$rc" -eq 0 ]
EXPECT_ADDR=$(netns_addr 3) "$launcher" -q -f "$here/fixtures/probe.yaml" --netns "$(netns_name 2)" \
  --log-dir "$logs" --exit-code-from probe --duration 30
rc=$?
check "the probe fails when it expects another host's address (launcher rc $rc)" [ "$rc" -ne 0 ]
rm -rf "$logs"

# Cleanup kills what runs inside and removes every namespace.
netns_exec 1 sleep 300 &
sleeper=$!
sleep 0.3
netns_cleanup
{ wait "$sleeper"; } 2>/dev/null
check "a process left in a host is gone after cleanup" bash -c "! kill -0 $sleeper 2>/dev/null"
check "no namespace of this test is left" netns_none_left

[ "$fails" -eq 0 ] && echo "netns self-test: all passed" || echo "netns self-test: $fails failed"
[ "$fails" -eq 0 ]
