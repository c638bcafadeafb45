#!/usr/bin/env python3
"""CPU of the mesh's processes over a window of its flight, from /proc (user + system time).

  cpu_window.py --warmup S --duration S --out FILE

Waits S seconds, takes every process whose name is one of the mesh's services (detector,
estimator, avoidance, simulator, ground-truth logger, pilot, the discovery server; not the
observers, the launchers, nor anything else on the machine, e.g. an in-process Monte Carlo
batch), waits --duration seconds
and takes them again. Writes one line per service kind: processes, cores (CPU seconds per
second, 1.0 = one core) and context switches per second; then `total cores=X`. A process that
ends or starts inside the window is left out (it has no two samples). resources.py's figures
(wait4's rusage) cover each process's whole life, start-up and shut-down included; these
cover the flight only.
"""
import argparse
import collections
import os
import time

# Process names (comm, at most 15 characters) of the mesh's services.
SERVICES = ("orcamesh_detect", "orcamesh_estima", "orcamesh_avoida", "orcamesh_sim", "orcamesh_ground",
            "orcamesh_pilot", "fast-discovery")
TICK = os.sysconf("SC_CLK_TCK")


def sample():
    out = {}
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            comm = open(f"/proc/{pid}/comm").read().strip()
            if not comm.startswith(SERVICES):
                continue
            stat = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
            ticks = int(stat[11]) + int(stat[12])  # utime, stime of every thread
            switches = 0
            for tid in os.listdir(f"/proc/{pid}/task"):
                for line in open(f"/proc/{pid}/task/{tid}/status"):
                    if "ctxt_switches" in line:
                        switches += int(line.split()[1])
            out[pid] = (comm, ticks, switches)
        except (OSError, IndexError, ValueError):
            continue  # ended while read
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--warmup", type=float, default=0.0)
    ap.add_argument("--duration", type=float, required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    time.sleep(a.warmup)
    t0, first = time.monotonic(), sample()
    time.sleep(a.duration)
    t1, last = time.monotonic(), sample()
    dt = t1 - t0
    kinds = collections.defaultdict(lambda: [0, 0.0, 0.0])
    for pid, (comm, ticks, switches) in last.items():
        if pid not in first or first[pid][0] != comm:
            continue
        k = kinds[comm]
        k[0] += 1
        k[1] += (ticks - first[pid][1]) / TICK / dt
        k[2] += (switches - first[pid][2]) / dt
    with open(a.out, "w") as f:
        for comm, (n, cores, switches) in sorted(kinds.items()):
            f.write(f"{comm} processes={n} cores={cores:.3f} ctx_per_s={switches:.0f}\n")
        f.write(f"total cores={sum(k[1] for k in kinds.values()):.3f} window_s={dt:.2f}\n")


if __name__ == "__main__":
    main()
