#!/usr/bin/env python3
"""The scenario suite's one table, from the batch results that orcamesh_experiments writes.

    suite_table.py OUT_DIR [OUT_DIR ...] [--readme README.md]

For every experiment folder directly under an OUT_DIR (one with outcomes.csv; shard folders are
skipped) one row, geometry x sensing x avoidance, read from the folder's experiment.csv (what the batch flew:
the experiment's `geometry:`, its sensing option or rig and active yaw, its passing rule). A
folder written before experiment.csv existed is labelled from its name: a "_keep_right" suffix is
the keep-right twin, "_active_yaw" and "_rig" the active-yaw and front_sides twins (the geometry
is the name without them); otherwise the paper's sensing and plain ORCA. When several folders
give the same geometry x sensing x avoidance, the row of the most trials is kept (of equal
counts, the later one: the later OUT_DIR, or within one the later name), so a larger batch
replaces a smaller one; each folder left out is named on stderr. Columns:
  trials          trials scored (failed ones are counted apart)
  collisions      trials with contact of the true ellipsoids (any pair)
  95 % upper      Wilson score upper bound (z = 1.96) on the per-trial collision rate; for 0 of n
                  it is 3.84 / (n + 3.84), close to the rule of three's 3 / n
  dances          pairs scored a reciprocal dance, of all pairs
  one non-coop.   pairs in which one drone never tracked the other
  smallest n      smallest normalised ellipsoid distance over all pairs (1 = contact)
  detour, time lost  the pilot's cost (pilot_cost.csv): median and largest over every deciding
                  drone of every trial
Writes suite_table.md in the last OUT_DIR; with --readme, also the README's block between
<!-- suite-table:begin ... --> and <!-- suite-table:end -->.
"""
import argparse
import csv
import math
import os
import statistics
import sys

BEGIN = "<!-- suite-table:begin (written by common/trial/tools/suite_table.py) -->"
END = "<!-- suite-table:end -->"
Z95 = 1.959963984540054


def wilson_upper(k, n, z=Z95):
    """Upper end of the Wilson score interval for k successes in n trials."""
    if n <= 0:
        return float("nan")
    p = k / n
    z2 = z * z
    centre = p + z2 / (2 * n)
    spread = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return min(1.0, (centre + spread) / (1 + z2 / n))


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def row_of(folder, name):
    rows = read_csv(os.path.join(folder, "outcomes.csv"))
    ok = [r for r in rows if r["outcome"] != "failed"]
    failed = len({r["trial"] for r in rows if r["outcome"] == "failed"})
    trials = {r["trial"] for r in ok}
    collided = {r["trial"] for r in ok if r["collision"] == "1"}
    costs = []
    cost_path = os.path.join(folder, "pilot_cost.csv")
    if os.path.exists(cost_path):
        costs = read_csv(cost_path)
    labels_path = os.path.join(folder, "experiment.csv")
    if os.path.exists(labels_path):
        labels = read_csv(labels_path)
        if len(labels) != 1:
            sys.exit(f"suite_table.py: {labels_path} must hold one row, has {len(labels)}")
        geometry, sensing, avoidance = labels[0]["geometry"], labels[0]["sensing"], labels[0]["avoidance"]
    else:  # written before experiment.csv: the shipped twins' suffixes say what they flew
        geometry, sensing, avoidance = name, "paper", "plain"
        if geometry.endswith("_keep_right"):
            geometry, avoidance = geometry[: -len("_keep_right")], "keep right"
        for suffix, label in (("_active_yaw", "active_yaw"), ("_rig", "front_sides")):
            if geometry.endswith(suffix):
                geometry, sensing = geometry[: -len(suffix)], label
    return {
        "name": name,
        "geometry": geometry,
        "sensing": sensing,
        "avoidance": avoidance,
        "trials": len(trials),
        "failed": failed,
        "collisions": len(collided),
        "upper": wilson_upper(len(collided), len(trials)),
        "pairs": len(ok),
        "dances": sum(r["outcome"] == "reciprocal_dance" for r in ok),
        "one_noncoop": sum(r["outcome"] == "one_noncooperative" for r in ok),
        "min_n": min((float(r["min_normalized_distance"]) for r in ok), default=float("nan")),
        "detour": [float(c["detour_m"]) for c in costs],
        "time_lost": [float(c["time_lost_s"]) for c in costs],
    }


def spread(values, fmt):
    if not values:
        return "–"
    return f"{fmt % statistics.median(values)} / {fmt % max(values)}"


def table(rows):
    out = ["| geometry | sensing | avoidance | trials | trials with a collision | 95 % upper bound on the collision rate | "
           "dances (of pairs) | one non-cooperative | smallest normalised distance | detour, median / max (m) | "
           "time lost, median / max (s) |",
           "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in sorted(rows, key=lambda r: (r["geometry"], r["sensing"] != "paper", r["sensing"], r["avoidance"] != "plain",
                                         r["name"])):
        pct = 100.0 * r["dances"] / r["pairs"] if r["pairs"] else float("nan")
        trials = f'{r["trials"]}' + (f' ({r["failed"]} failed)' if r["failed"] else "")
        out.append(f'| {r["geometry"]} | {r["sensing"]} | {r["avoidance"]} | {trials} | {r["collisions"]} | '
                   f'{100.0 * r["upper"]:.2f} % | {r["dances"]} of {r["pairs"]} ({pct:.1f} %) | {r["one_noncoop"]} | '
                   f'{r["min_n"]:.3f} | {spread(r["detour"], "%.2f")} | {spread(r["time_lost"], "%.2f")} |')
    return "\n".join(out) + "\n"


def update_readme(readme, block):
    with open(readme) as f:
        text = f.read()
    b, e = text.find(BEGIN), text.find(END)
    if b < 0 or e < b:
        sys.exit(f"suite_table.py: {readme} has no block {BEGIN} ... {END}")
    with open(readme, "w") as f:
        f.write(text[:b] + BEGIN + "\n\n" + block + "\n" + text[e:])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out_dir", nargs="+")
    ap.add_argument("--readme")
    a = ap.parse_args()
    kept = {}
    for out_dir in a.out_dir:
        for name in sorted(os.listdir(out_dir)):
            folder = os.path.join(out_dir, name)
            if os.path.isdir(folder) and not name.endswith(".shards") and os.path.exists(os.path.join(folder, "outcomes.csv")):
                r = row_of(folder, name)
                key = (r["geometry"], r["sensing"], r["avoidance"])
                if key not in kept or r["trials"] >= kept[key]["trials"]:
                    if key in kept:
                        print(f"suite_table.py: {kept[key]['folder']} ({kept[key]['trials']} trials) replaced by "
                              f"{folder} ({r['trials']})", file=sys.stderr)
                    r["folder"] = folder
                    kept[key] = r
                else:
                    print(f"suite_table.py: {folder} ({r['trials']} trials) left out for {kept[key]['folder']} "
                          f"({kept[key]['trials']})", file=sys.stderr)
    rows = list(kept.values())
    if not rows:
        sys.exit(f"suite_table.py: no experiment folder with outcomes.csv in {' '.join(a.out_dir)}")
    block = table(rows)
    with open(os.path.join(a.out_dir[-1], "suite_table.md"), "w") as f:
        f.write(block)
    if a.readme:
        update_readme(a.readme, block)
    sys.stdout.write(block)
    return 0


if __name__ == "__main__":
    sys.exit(main())
