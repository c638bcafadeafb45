# Network-namespace test hosts for orcamesh's multi-host tests. Source this file from bash.
#
#   source tests/netns/netns.sh
#   netns_require                   # exit 77 (ctest SKIP) with a clear message if namespaces
#                                   # cannot be made here (no root, no ip netns, no veth)
#   netns_create 3                  # hosts $NETNS_PREFIX-h1..h3 on a private bridge
#   netns_exec 2 ping -c1 10.77.0.1 # run a command on host 2
#   netns_loss 2 10                 # 10 % random loss on host 2's link, both directions
#   netns_cleanup                   # kill what runs in them and delete them (also on EXIT)
#
# Layout: one namespace "<prefix>-br" holds the bridge br0; host i is namespace "<prefix>-hi"
# with eth0 = 10.77.0.i/24, joined to br0 by a veth pair created inside the bridge namespace.
# Nothing is created in the root namespace: the test subnet exists only inside these
# namespaces, so no packet can be routed off the machine. Every namespace has loopback up and
# no default route. Names are unique per call (pid + random), so tests can run in parallel.
#
# MTU: every link is NETNS_MTU bytes (default 9000, jumbo frames as on a wired robot LAN). The
# simulator on the world host sends each drone its camera images (640x360 mono, 230 KB, 30 Hz;
# on a real drone the camera is on board and images never cross a link): at 1500 bytes each
# 64 KB datagram is 45 IP fragments, and fragmentation and reassembly on the bridge were a large
# share of an 8-drone mesh's CPU (tests/multihost/README.md). NETNS_MTU=1500 gives the old links.
#
# Loss: `tc qdisc netem` is used where the kernel has it; otherwise (kernels without the
# sch_netem module, as on this project's CI machines) an nftables rule in the host drops each
# packet in and out of eth0 with the given probability (numgen random), which is the same
# independent per-packet loss.

NETNS_SUBNET_PREFIX=${NETNS_SUBNET_PREFIX:-10.77.0}
NETNS_MTU=${NETNS_MTU:-9000}
NETNS_HOSTS=()
NETNS_BRIDGE=""
NETNS_PREFIX=""

netns_log() { echo "netns: $*" >&2; }

# Exits 77 (ctest's skip code for these tests) when namespaces cannot be made.
netns_require() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIP: network namespaces need root (ip netns add); run the tests as root" >&2
    exit 77
  fi
  if ! command -v ip >/dev/null 2>&1; then
    echo "SKIP: iproute2 (ip) is not installed" >&2
    exit 77
  fi
  local probe="omprobe-$$-$RANDOM"
  if ! ip netns add "$probe" 2>/dev/null; then
    echo "SKIP: this machine does not allow creating network namespaces (ip netns add failed)" >&2
    exit 77
  fi
  if ! ip -n "$probe" link add vprobe0 type veth peer name vprobe1 2>/dev/null ||
     ! ip -n "$probe" link add brprobe type bridge 2>/dev/null; then
    ip netns del "$probe" 2>/dev/null
    echo "SKIP: veth pairs or bridges cannot be created in a network namespace here" >&2
    exit 77
  fi
  ip netns del "$probe"
}

# netns_create N: bridge namespace + N hosts. Installs the cleanup trap.
netns_create() {
  local n=$1 i
  NETNS_PREFIX="om$$r$RANDOM"
  NETNS_BRIDGE="$NETNS_PREFIX-br"
  trap netns_cleanup EXIT
  trap 'netns_cleanup; exit 130' INT
  trap 'netns_cleanup; exit 143' TERM
  ip netns add "$NETNS_BRIDGE"
  ip -n "$NETNS_BRIDGE" link set lo up
  ip -n "$NETNS_BRIDGE" link add br0 type bridge
  ip -n "$NETNS_BRIDGE" link set br0 up
  for ((i = 1; i <= n; i++)); do
    local host="$NETNS_PREFIX-h$i"
    ip netns add "$host"
    NETNS_HOSTS+=("$host")
    ip -n "$host" link set lo up
    # Both ends are made in the bridge namespace; the host end moves straight into its host.
    ip -n "$NETNS_BRIDGE" link add "vh$i" type veth peer name eth0 netns "$host"
    ip -n "$NETNS_BRIDGE" link set "vh$i" mtu "$NETNS_MTU"
    ip -n "$host" link set eth0 mtu "$NETNS_MTU"
    ip -n "$NETNS_BRIDGE" link set "vh$i" master br0
    ip -n "$NETNS_BRIDGE" link set "vh$i" up
    ip -n "$host" addr add "$NETNS_SUBNET_PREFIX.$i/24" dev eth0
    ip -n "$host" link set eth0 up
  done
}

# Name of host i's namespace.
netns_name() { echo "$NETNS_PREFIX-h$1"; }
# Address of host i.
netns_addr() { echo "$NETNS_SUBNET_PREFIX.$1"; }

# netns_exec I CMD...: runs CMD on host I.
netns_exec() {
  local i=$1
  shift
  ip netns exec "$NETNS_PREFIX-h$i" "$@"
}

# netns_loss I PERCENT: random loss of PERCENT % on host I's link (each direction).
netns_loss() {
  local i=$1 pct=$2 host="$NETNS_PREFIX-h$1"
  if ip -n "$host" qdisc add dev eth0 root netem loss "$pct%" 2>/dev/null; then
    netns_log "host $i: tc netem loss $pct% on eth0 (egress)"
    # netem shapes egress only; the bridge side's egress is this host's ingress.
    ip -n "$NETNS_BRIDGE" qdisc add dev "vh$i" root netem loss "$pct%"
    return 0
  fi
  ip netns exec "$host" nft -f - <<NFT
table inet orcamesh_loss {
  chain in  { type filter hook input  priority 0; iifname "eth0" numgen random mod 100 < $pct drop; }
  chain out { type filter hook output priority 0; oifname "eth0" numgen random mod 100 < $pct drop; }
}
NFT
  netns_log "host $i: no tc netem in this kernel; nftables drops $pct% of packets in and out of eth0"
}

# Kills every process in our namespaces, then deletes them. Idempotent.
netns_cleanup() {
  local ns pids
  for ns in "${NETNS_HOSTS[@]}" "$NETNS_BRIDGE"; do
    [ -n "$ns" ] || continue
    [ -e "/var/run/netns/$ns" ] || continue
    pids=$(ip netns pids "$ns" 2>/dev/null)
    if [ -n "$pids" ]; then
      kill -TERM $pids 2>/dev/null
      sleep 0.5
      pids=$(ip netns pids "$ns" 2>/dev/null)
      [ -n "$pids" ] && kill -KILL $pids 2>/dev/null
    fi
    ip netns del "$ns" 2>/dev/null
  done
  NETNS_HOSTS=()
  NETNS_BRIDGE=""
}

# True (0) when no namespace of this prefix is left.
netns_none_left() {
  ! ip netns list 2>/dev/null | grep -q "^$NETNS_PREFIX-"
}
