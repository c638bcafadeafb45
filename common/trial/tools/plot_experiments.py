#!/usr/bin/env python3
"""Figures of the paper's experiments from the CSVs that orcamesh_experiments writes.

    plot_experiments.py OUT_DIR

For every experiment folder under OUT_DIR it draws what its files allow:
  error_bins.csv (+ error_samples.csv) -> error_vs_distance.png  (bias and std per bin)
  trajectory_dance.csv                 -> top_view_dance.png
  trajectory_smooth.csv                -> top_view_smooth.png
  convergence.csv + convergence_fit.csv -> noncooperative_convergence.png
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


MODE = {"mesh": "through the mesh", "in_process": "in process"}


def mode_of(folder, fmt=" (%s)"):
    """' (through the mesh)' / ' (in process)' from outcomes.csv's mode column ('' if none)."""
    rows = read_csv(os.path.join(folder, "outcomes.csv"))
    m = rows[0].get("mode") if rows else None
    return fmt % MODE[m] if m in MODE else ""


def plot_error(folder):
    bins = [b for b in read_csv(os.path.join(folder, "error_bins.csv")) if int(b["count"]) > 0]
    if not bins:
        return None
    mid = [(float(b["lo_m"]) + float(b["hi_m"])) / 2 for b in bins]
    los = [float(b["mean_los_m"]) for b in bins]
    std = [float(b["std_los_m"]) for b in bins]
    bias = [float(b["bias_norm_m"]) for b in bins]
    tot = [float(b["std_total_m"]) for b in bins]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    samples = os.path.join(folder, "error_samples.csv")
    if os.path.exists(samples):
        rows = read_csv(samples)
        step = max(1, len(rows) // 4000)
        ax.scatter([float(r["true_distance_m"]) for r in rows[::step]],
                   [float(r["los_error_m"]) for r in rows[::step]],
                   s=3, alpha=0.25, color="0.5", label="each estimate (LOS error)")
    ax.errorbar(mid, los, yerr=std, fmt="o-", color="C0", capsize=3,
                label="mean line-of-sight error ± std (< 0: distance underestimated)")
    ax.plot(mid, bias, "s--", color="C1", label="bias as vector norm |mean e|")
    ax.plot(mid, tot, "^:", color="C2", label="total std sqrt(E|e - mean e|²)")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xlabel("true distance (m)")
    ax.set_ylabel("relative position error (m)")
    ax.set_title("Estimated relative position vs motion capture" + mode_of(folder))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    out = os.path.join(folder, "error_vs_distance.png")
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_top_view(folder, which):
    path = os.path.join(folder, "trajectory_%s.csv" % which)
    if not os.path.exists(path):
        return None
    rows = read_csv(path)
    fig, ax = plt.subplots(figsize=(7, 3.6))
    drones = sorted({r["drone"] for r in rows})
    trial = rows[0]["trial"] if rows else "?"
    for k, d in enumerate(drones):
        tr = [r for r in rows if r["drone"] == d and r["kind"] == "truth"]
        xs = [float(r["x_m"]) for r in tr]
        ys = [float(r["y_m"]) for r in tr]
        ax.plot(xs, ys, color="C%d" % k, label=d + " (motion capture)")
        if xs:
            ax.plot(xs[0], ys[0], "o", color="C%d" % k)
        pu = [r for r in rows if r["drone"] == d and r["kind"] == "push"]
        pu = [r for r in pu if math.hypot(float(r["ux_mps"]), float(r["uy_mps"])) > 0.05][::8]
        if pu:
            ax.quiver([float(r["x_m"]) for r in pu], [float(r["y_m"]) for r in pu],
                      [float(r["ux_mps"]) for r in pu], [float(r["uy_mps"]) for r in pu],
                      color="C%d" % k, alpha=0.5, angles="xy", scale_units="xy", scale=1.0, width=0.003)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("world x (m)")
    ax.set_ylabel("world y (m)")
    title = "reciprocal dance" if which == "dance" else "smooth avoidance"
    ax.set_title("Top view, %s (trial %s%s); arrows: ORCA correction on the pilot's velocity"
                 % (title, trial, mode_of(folder, ", %s")),
                 fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(folder, "top_view_%s.png" % which)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def plot_convergence(folder):
    path = os.path.join(folder, "convergence.csv")
    fit_path = os.path.join(folder, "convergence_fit.csv")
    if not (os.path.exists(path) and os.path.exists(fit_path)):
        return None
    rows = read_csv(path)
    fits = {f["trial"]: f for f in read_csv(fit_path)}
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    shown = 0
    dt = None
    k_gain = None
    for trial, f in sorted(fits.items(), key=lambda kv: int(kv[0])):
        if f["ok"] != "1":
            continue
        t0 = float(f["t0_s"])
        a = float(f["amplitude_mps"])
        dt = float(f["control_period_s"])
        k_gain = float(f["vehicle_gain_per_s"])
        tr = [r for r in rows if r["trial"] == trial]
        ts = [float(r["t_s"]) - t0 for r in tr]
        # u is a correction only inside the velocity obstacle (outside it is the margin).
        us = [float(r["u_norm_mps"]) if r["in_velocity_obstacle"] == "1" else 0.0 for r in tr]
        pts = [(t, u / a) for t, u in zip(ts, us) if -0.5 <= t <= 3.0 and u > 0]
        ax.semilogy([p[0] for p in pts], [p[1] for p in pts], ".", ms=2, alpha=0.5,
                    color="C%d" % (shown % 10))
        cs = [(float(r["t_s"]), float(r["correction_norm_mps"])) for r in tr]
        ax2.plot([c[0] for c in cs], [c[1] for c in cs], lw=0.8, alpha=0.7, color="C%d" % (shown % 10))
        shown += 1
    if shown and dt and k_gain:
        t = [i * 0.01 for i in range(0, 301)]
        ax.semilogy(t, [2.0 ** (-x / dt) for x in t], "k--",
                    label="paper, instantaneous dynamics: 2^(-t/Δt), Δt = %.3f s" % dt)
        ax.semilogy(t, [math.exp(-k_gain * x / 2) for x in t], "r-",
                    label="paper, vehicle with gain k: e^(-k t/2), k = %.2f 1/s" % k_gain)
        halv = sorted(float(f["halving_time_s"]) for f in fits.values() if f["ok"] == "1")
        med = halv[len(halv) // 2]
        ax.semilogy(t, [2.0 ** (-x / med) for x in t], "b:", label="fit, median halving time %.3f s" % med)
    ax.set_ylim(1e-3, 2)
    ax.set_xlim(-0.5, 3.0)
    ax.set_xlabel("time since the peak correction (s)")
    ax.set_ylabel("|u| / |u| at peak")
    ax.set_title("ORCA correction against a non-cooperative drone" + mode_of(folder), fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    ax2.set_xlabel("trial time (s)")
    ax2.set_ylabel("|v_cmd - v_pref| (m/s)")
    ax2.set_title("Difference between pilot input and command (the paper's figure)", fontsize=10)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    out = os.path.join(folder, "noncooperative_convergence.png")
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    for name in sorted(os.listdir(root)):
        folder = os.path.join(root, name)
        if not os.path.isdir(folder) or not os.path.exists(os.path.join(folder, "outcomes.csv")):
            continue
        for out in (plot_error(folder), plot_top_view(folder, "dance"), plot_top_view(folder, "smooth"),
                    plot_convergence(folder)):
            if out:
                print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
