#!/usr/bin/python3
"""Figures of `spherecover study --out DIR` (docs/study.md).

Usage: study.py DIR
Reads DIR/study.json and writes
  DIR/study_counts.{png,svg}  N against n, one line per grid point (L delta, mu/(L eps));
                              filled markers exact counts, hollow ones estimates;
                              dashed: the Coxeter-Few-Rogers heuristic tau_n (R*/eps)^n;
                              estimates beyond int64 (n_centers_saturated) are left out
  DIR/study_budget.{png,svg}  the smallest R* (units of mu/L) against the budget B,
                              one line per n, when delta must hold ceil(B/c) measured
                              policies (left: this machine's cores, right: --cores)
  DIR/study_timing.{png,svg}  the time of a horizon's N policies against delta
                              (this machine's cores and --cores); below the diagonal
                              the horizon fits inside delta
Uses Debian's python3-matplotlib; computes nothing but the drawing.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, d, name):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(d, name + "." + ext), dpi=130, bbox_inches="tight")
    plt.close(fig)


def grid_rows(meta):
    """The grid's rows: with rows at the one-sided rate (study --one-sided-rate),
    those that name their counterpart, which are drawn through them."""
    rows = meta["rows"]
    if any("one_sided" in r for r in rows):
        return [r for r in rows if "one_sided" in r]
    return rows


def counts(meta, d):
    rows = grid_rows(meta)
    points = sorted({(r["l_delta"], r["mu_ratio"]) for r in rows}, key=lambda p: p[0] + p[1] * 1e-3)
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    cmap = plt.get_cmap("viridis")
    for i, (a, m) in enumerate(points):
        sel = sorted((r for r in rows if r["l_delta"] == a and r["mu_ratio"] == m and r["n_centers"]
                      and not r.get("n_centers_saturated")),
                     key=lambda r: r["dim"])
        if not sel:
            continue
        c = cmap(i / max(1, len(points) - 1))
        ratio = sel[0]["ratio"]
        ax.plot([r["dim"] for r in sel], [r["n_centers"] for r in sel], "-", color=c, lw=1,
                label="L$\\delta$=%g, $\\mu$/(L$\\epsilon$)=%g (R*/$\\epsilon$=%.3g)" % (a, m, ratio))
        ex = [r for r in sel if r["exact"]]
        es = [r for r in sel if not r["exact"]]
        ax.plot([r["dim"] for r in ex], [r["n_centers"] for r in ex], "o", color=c, ms=4)
        ax.plot([r["dim"] for r in es], [r["n_centers"] for r in es], "o", mfc="none", color=c, ms=4)
        ax.plot([r["dim"] for r in sel], [r["cfr_bound"] for r in sel], "--", color=c, lw=0.6)
    ax.set_yscale("log")
    ax.set_xlabel("state dimension n")
    ax.set_ylabel("N, cover centres per horizon")
    ax.set_title("Policies per horizon (filled: exact count, hollow: estimate; dashed: CFR)")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save(fig, d, "study_counts")


def budget(meta, d):
    timings = meta["timings"]
    cores = sorted({p["cores"] for t in timings for p in t["timed_budgets"]})
    fig, axes = plt.subplots(1, len(cores), figsize=(11, 4.6), sharey=True, squeeze=False)
    cmap = plt.get_cmap("plasma")
    dims = sorted(t["dim"] for t in timings)
    for ax, c in zip(axes[0], cores):
        for t in timings:
            pts = [p for p in t["timed_budgets"] if p["cores"] == c and p["min_steady_bound_over_mu_L"]]
            if not pts:
                continue
            col = cmap((t["dim"] - dims[0]) / max(1, dims[-1] - dims[0]))
            ax.plot([p["budget"] for p in pts], [p["min_steady_bound_over_mu_L"] for p in pts], "o-",
                    color=col, ms=3, lw=1, label="n=%d" % t["dim"])
            es = [p for p in pts if not p["exact"]]
            ax.plot([p["budget"] for p in es], [p["min_steady_bound_over_mu_L"] for p in es], "o",
                    mfc="white", color=col, ms=3)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("budget B (policies per horizon)")
        ax.set_title("%d cores: delta = ceil(B/%d) t_policy" % (c, c))
        ax.grid(True, which="both", lw=0.3)
    axes[0][0].set_ylabel("smallest R* / (mu/L)")
    axes[0][-1].legend(fontsize=6, ncol=2)
    save(fig, d, "study_budget")


def timing(meta, d):
    rows = [r for r in grid_rows(meta) if r.get("horizon_seconds") is not None]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), sharey=True)
    cmap = plt.get_cmap("plasma")
    dims = sorted({r["dim"] for r in rows}) or [2]
    for ax, key, c in ((axes[0], "horizon_seconds", meta["local_cores"]),
                       (axes[1], "horizon_at_cores_seconds", meta["cores"])):
        for n in dims:
            sel = sorted((r for r in rows if r["dim"] == n and r[key]), key=lambda r: r["delta_seconds"])
            col = cmap((n - dims[0]) / max(1, dims[-1] - dims[0]))
            ax.plot([r["delta_seconds"] for r in sel], [r[key] for r in sel], "o", color=col, ms=3,
                    label="n=%d" % n)
        lo = min([r["delta_seconds"] for r in rows] or [0.01])
        hi = max([r["delta_seconds"] for r in rows] or [1.0])
        ax.plot([lo, hi], [lo, hi], "k--", lw=0.8, label="= delta (fits below)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("delta (s), L = 1")
        ax.set_title("time of N OCP policies on %d cores (measured t_policy)" % c)
        ax.grid(True, which="both", lw=0.3)
    axes[0].set_ylabel("precomputation per horizon (s)")
    axes[1].legend(fontsize=6, ncol=2)
    save(fig, d, "study_timing")


def main(d):
    with open(os.path.join(d, "study.json")) as f:
        meta = json.load(f)
    counts(meta, d)
    budget(meta, d)
    timing(meta, d)
    print("study.py: wrote %s/study_{counts,budget,timing}.{png,svg}" % d)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
