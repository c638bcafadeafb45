#!/usr/bin/env python3
"""Checks that two experiment output folders hold the same report, figure for figure.

    same_report.py A B

Every file of A (results.md, and in each experiment folder summary.md and every CSV) must be in B
with the same content, and B must hold no report file that A lacks. Measured wall times are the
only thing allowed to differ: the "S s wall time" of a summary (and a sharded batch's
"(the sum of N shards)" after it) and the CSV columns named wall_s. Shard folders
(<name>.shards/), Slurm logs and figures (PNG) are not compared. Prints one line per difference
and exits 1 when there is any; prints what it compared and exits 0 otherwise.
"""
import csv
import io
import os
import re
import sys

WALL = re.compile(r"[0-9.]+ s wall time( \(the sum of [0-9]+ shards\))?")
SKIP_DIRS = ("slurm-logs",)


def report_files(root):
    out = set()
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if not d.endswith(".shards") and d not in SKIP_DIRS]
        for f in files:
            if f.endswith((".md", ".csv")):
                out.add(os.path.relpath(os.path.join(folder, f), root))
    return out


def normalised(path):
    with open(path, newline="") as f:
        text = f.read()
    if path.endswith(".md"):
        return WALL.sub("WALL s wall time", text)
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return text
    keep = [i for i, name in enumerate(rows[0]) if not name.endswith("wall_s")]
    return "\n".join(",".join(r[i] if i < len(r) else "" for i in keep) for r in rows)


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    a, b = sys.argv[1], sys.argv[2]
    fa, fb = report_files(a), report_files(b)
    problems = [f"only in {a}: {f}" for f in sorted(fa - fb)] + [f"only in {b}: {f}" for f in sorted(fb - fa)]
    if not fa:
        problems.append(f"no report file in {a}")
    for f in sorted(fa & fb):
        ta, tb = normalised(os.path.join(a, f)), normalised(os.path.join(b, f))
        if ta != tb:
            la, lb = ta.splitlines(), tb.splitlines()
            line = next((i for i in range(min(len(la), len(lb))) if la[i] != lb[i]), min(len(la), len(lb)))
            show = lambda ls: ls[line] if line < len(ls) else "<end of file>"  # noqa: E731
            problems.append(f"differs: {f} line {line + 1}:\n  {a}: {show(la)}\n  {b}: {show(lb)}")
    for p in problems:
        print(p)
    if problems:
        return 1
    print(f"same report: {len(fa)} files ({', '.join(sorted(fa))}), wall times aside")
    return 0


if __name__ == "__main__":
    sys.exit(main())
