#!/bin/bash
# deploy/slurm/submit.sh against a real single-node Slurm: the shards of a small batch run as an
# array job, the merge after them, and the merged report equals the batch run whole.
#
#   slurm_array_test.sh BUILD_DIR SOURCE_DIR        (root; exit 77 = skipped without root)
#
# Everything the test starts lives in one network namespace that it makes with loopback only
# (no other interface, no route), so slurmctld and slurmd, which bind every address of their
# namespace, can be reached on 127.0.0.1 only. munged, slurmctld and slurmd run from Debian's
# packages with the test's own key, socket, slurm.conf, spool and state in a temporary folder;
# nothing of /etc/slurm, /etc/munge or a running cluster is used. On exit (also on failure or a
# signal) every process in the namespace is stopped (TERM, then KILL), the namespace deleted and
# the folder removed; the test then checks that none of its daemons is left.
#
# Cost: 3 trials of ci_head_on_small run whole, 3 as shards (one each), one merge; about 10 s of
# daemon start-up.
set -uo pipefail
build=$1 src=$2
bin=$build/common/trial/orcamesh_experiments
exp=$src/deploy/scenarios/experiments/ci_head_on_small.yaml
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIP: a single-node Slurm needs root (slurmd); run the tests as root" >&2
  exit 77
fi
for tool in munged slurmctld slurmd sbatch scontrol sinfo ip; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is missing (deploy/install-deps.sh installs it)"; exit 1; }
done

tmp=$(mktemp -d /tmp/orcamesh-slurm-test.XXXXXX)
chmod 755 "$tmp"
ns="omslurm$$r$RANDOM"
fails=0 passes=0
ok() { echo "ok: $*"; passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
# nsenter, not ip netns exec: the latter mounts a fresh /sys, which hides the cgroup file
# systems slurmd needs at start.
in_ns() { nsenter --net="/run/netns/$ns" env SLURM_CONF="$tmp/slurm.conf" "$@"; }
# A long step runs bounded (well inside ctest's TIMEOUT, so the test always cleans up itself)
# and in the background, so that a TERM or INT reaches the cleanup at once.
bounded() {
  local limit=$1
  shift
  timeout "$limit" "$@" &
  wait $!
}

cleanup() {
  local pids p i
  trap '' INT TERM  # a signal during the cleanup must not cut it short
  if ip netns list | grep -qw "$ns"; then
    in_ns scontrol shutdown >/dev/null 2>&1
    for i in $(seq 1 50); do
      pids=$(ip netns pids "$ns" 2>/dev/null)
      [ -z "$pids" ] && break
      [ "$i" -eq 20 ] && kill -TERM $pids 2>/dev/null
      [ "$i" -eq 40 ] && kill -KILL $pids 2>/dev/null
      sleep 0.2
    done
    ip netns del "$ns"
  fi
  # munged takes the socket's folder, not the namespace: stop it by its own pid file.
  if [ -f "$tmp/munged.pid" ]; then
    p=$(cat "$tmp/munged.pid")
    kill -TERM "$p" 2>/dev/null
    for i in $(seq 1 25); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$p" 2>/dev/null
  fi
  rm -f "$tmp/munged.pid"
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

ip netns add "$ns" || { echo "FAIL: cannot make a network namespace"; exit 1; }
ip -n "$ns" link set lo up
# A second loopback address: glibc's AI_ADDRCONFIG counts no IPv4 as configured while 127.0.0.1
# is the only one, and Slurm's getaddrinfo(NULL, port) for its listening socket then fails.
ip -n "$ns" addr add 127.0.0.2/8 dev lo

# munge: the test's own key and socket.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/out"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
in_ns munged --force --socket="$tmp/munge/munge.socket" --key-file="$tmp/munge/munge.key" \
  --log-file="$tmp/munged.log" --pid-file="$tmp/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  || { bad "munged did not start:"; cat "$tmp/munged.log"; exit 1; }

host=$(hostname -s)
cat >"$tmp/slurm.conf" <<CONF
ClusterName=orcamesh-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=6817
SlurmdPort=6818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
NodeName=orcanode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=2000 State=UNKNOWN
PartitionName=test Nodes=orcanode Default=YES MaxTime=30 State=UP
CONF

in_ns slurmctld -D -f "$tmp/slurm.conf" >"$tmp/slurmctld.out" 2>&1 &
in_ns slurmd -D -N orcanode -f "$tmp/slurm.conf" >"$tmp/slurmd.out" 2>&1 &
up=0
for i in $(seq 1 60); do
  if in_ns timeout 5 sinfo -h -N -o "%T" 2>/dev/null | grep -qE "^(idle|mixed|allocated)"; then up=1; break; fi
  [ -z "$(jobs -r)" ] && break  # both daemons have exited
  sleep 0.5
done
if [ "$up" -eq 1 ]; then
  ok "single-node Slurm up in its own namespace ($(in_ns sinfo -h -N -o '%N %T %c CPUs'))"
else
  bad "the node never became idle"; tail -n 20 "$tmp/slurmctld.log" "$tmp/slurmd.log" "$tmp"/*.out 2>&1
  exit 1
fi
listen=$(in_ns ss -Hltnu 2>/dev/null | awk '{print $5}' | sort -u | tr '\n' ' ')
if [ -n "$listen" ] && ! ip -n "$ns" -o addr | awk '{print $2}' | grep -qv '^lo$'; then
  ok "the daemons listen only in a namespace whose one interface is loopback: $listen"
else
  bad "listening sockets '$listen' or interfaces other than lo: $(ip -n "$ns" -o link)"
fi

# The batch run whole (outside Slurm), then the same batch through the array and the merge.
# With --passing-rule, which submit.sh must hand to the shards and to the merge alike.
bounded 120 "$bin" "$exp" --limit 3 --passing-rule keep_right --out "$tmp/whole" --no-plots --quiet --threads 2 \
  >"$tmp/whole.log" 2>&1 ||
  { bad "the batch run whole failed"; cat "$tmp/whole.log"; }
if bounded 150 nsenter --net="/run/netns/$ns" env SLURM_CONF="$tmp/slurm.conf" bash "$src/deploy/slurm/submit.sh" \
     --shards 3 --limit 3 --passing-rule keep_right --out "$tmp/out" --bin "$bin" --wait "$exp" -- --no-plots \
     >"$tmp/submit.log" 2>&1; then
  ok "array of 3 shards and the merge ran: $(tail -n 1 "$tmp/submit.log")"
else
  bad "the array or the merge failed:"; cat "$tmp/submit.log" "$tmp"/out/slurm-logs/*.out 2>/dev/null
fi
n=$(ls -d "$tmp"/out/ci_head_on_small-keep_right.shards/*-of-3 2>/dev/null | wc -l)
[ "$n" -eq 3 ] && ok "3 shard folders written by the array's tasks" || bad "$n shard folders, not 3"
if /usr/bin/python3 "$src/tests/experiments/same_report.py" "$tmp/whole" "$tmp/out"; then
  ok "the merged report of the Slurm array equals the batch run whole"
else
  bad "the merged report differs from the batch run whole"
fi

cleanup_check() {
  local left
  left=$(pgrep -af -- "$tmp" | grep -v pgrep)
  if [ -n "$left" ]; then echo "FAIL: left running: $left"; return 1; fi
  echo "ok: no munged, slurmctld, slurmd or job of the test is left"
}
cleanup  # again on EXIT, where it finds nothing left to do
cleanup_check || fails=$((fails + 1))
echo "slurm_array: $passes checks passed, $fails failed"
[ "$fails" -eq 0 ]
