#!/usr/bin/env python3
"""CPU and memory per service of a run, from orcamesh_launch's status files.

  resources.py RUN_DIR        (reads RUN_DIR/*/status.json)

Prints one line per service: host label, service, starts, CPU time, wall time, mean CPU load
(CPU / wall, 1.0 = one core) and peak resident memory. Figures come from wait4's rusage of the
service's own process, so they cover finished runs only (the launcher writes them at its end).
"""
import glob
import json
import os
import sys

rows = []
for path in sorted(glob.glob(os.path.join(sys.argv[1], "*", "status.json"))):
    label = os.path.basename(os.path.dirname(path))
    for s in json.load(open(path))["services"]:
        rows.append((label, s["name"], s["starts"], s.get("cpu_s", 0.0), s.get("wall_s", 0.0),
                     s.get("cpu_fraction", 0.0), s.get("max_rss_kib", 0) / 1024.0))
print(f"{'host':8} {'service':20} {'starts':>6} {'cpu_s':>8} {'wall_s':>8} {'cores':>6} {'rss_MiB':>8}")
for r in rows:
    print(f"{r[0]:8} {r[1]:20} {r[2]:6d} {r[3]:8.2f} {r[4]:8.2f} {r[5]:6.2f} {r[6]:8.1f}")
total = sum(r[3] for r in rows)
wall = max((r[4] for r in rows), default=0.0)
print(f"total CPU {total:.1f} s over {wall:.1f} s wall = {total / wall if wall else 0:.2f} cores")
