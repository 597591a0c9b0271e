#!/usr/bin/python3
"""Figures like the paper's Figs. 3 and 4 from the output of
`spherecover paper-example --out DIR`.

Usage: paper_example.py DIR
Reads DIR/{phi_grid,trajectory,nominal,boundaries,covers}.csv, the
paper_placement_* logs, variant_boundaries.csv and paper_example.json, and
writes DIR/fig3.{png,svg} and DIR/fig4.{png,svg}. Uses Debian's
python3-matplotlib and python3-numpy; computes nothing but the drawing.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def col(rows, key, cast=float):
    return np.array([cast(r[key]) if r[key] != "" else np.nan for r in rows])


def by_horizon(rows):
    out = {}
    for r in rows:
        out.setdefault(int(r["horizon"]), []).append((float(r["x0"]), float(r["x1"])))
    return {k: np.array(v) for k, v in out.items()}


def world(ax, meta):
    w = meta["world"]
    ax.add_patch(plt.Circle(w["workspace_center"], w["workspace_radius"], fill=False, color="k", lw=1.2))
    for o in w["obstacles"]:
        ax.add_patch(plt.Circle(o["center"], o["radius"], color="0.6", alpha=0.8))


def main(d):
    meta = json.load(open(os.path.join(d, "paper_example.json")))
    grid = read(os.path.join(d, "phi_grid.csv"))
    xs = np.unique(col(grid, "x"))
    ys = np.unique(col(grid, "y"))
    phi = col(grid, "phi").reshape(len(ys), len(xs))
    traj = by_horizon(read(os.path.join(d, "trajectory.csv")))
    nom = by_horizon(read(os.path.join(d, "nominal.csv")))
    bnd = read(os.path.join(d, "boundaries.csv"))
    var = read(os.path.join(d, "variant_boundaries.csv"))
    start = meta["start"]

    # Fig. 3: contours of phi, the trajectories, the horizon ends. With the
    # paper's gain K = 0.01 the loop moves about 0.01 in its 50 horizons, so
    # the right panel shows it magnified around the start (the left panel
    # marks that window); the variant's gain crosses the workspace.
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(12.8, 6.6))
    px = np.concatenate([p[:, 0] for p in traj.values()])
    py = np.concatenate([p[:, 1] for p in traj.values()])
    half = 0.6 * max(px.max() - px.min(), py.max() - py.min(), 1e-3)
    cx, cy = 0.5 * (px.max() + px.min()), 0.5 * (py.max() + py.min())
    window = (cx - half, cx + half, cy - half, cy + half)
    for a, full in ((ax, True), (zoom, False)):
        a.contour(xs, ys, phi, levels=np.linspace(0.05, 0.95, 19), linewidths=0.6, cmap="viridis")
        world(a, meta)
        if full:
            vx, vy = col(var, "measured_x0"), col(var, "measured_x1")
            a.plot(np.r_[start[0], vx], np.r_[start[1], vy], "-", color="tab:orange", lw=1.2,
                   label="variant K = %g (true, boundaries)" % meta["variant"]["K"])
        for k, p in traj.items():
            a.plot(p[:, 0], p[:, 1], "-", color="tab:red", lw=1.5, label="perturbed (K = 0.01)" if k == 0 else None)
        for k, p in nom.items():
            a.plot(p[:, 0], p[:, 1], ":", color="tab:blue", lw=1.2, label="nominal" if k == 0 else None)
        a.plot(col(bnd, "measured_x0"), col(bnd, "measured_x1"), "o", color="0.3", ms=2 if full else 2.5,
               mfc="none", mew=0.6, label="horizon ends", zorder=1)
        a.plot([start[0]], [start[1]], "o", color="k", ms=5, label="start")
        a.set_aspect("equal")
    ax.plot([0], [0], "*", color="k", ms=8, label="goal")
    # The window is some 0.02 wide: its frame is drawn at least 0.08 wide to be seen.
    mark = max(half, 0.04)
    ax.add_patch(plt.Rectangle((cx - mark, cy - mark), 2 * mark, 2 * mark, fill=False, color="tab:red",
                               lw=1.0, label="around the right panel's window"))
    ax.set_xlim(-1.05, 1.05)
    ax.set_ylim(-1.05, 1.05)
    ax.set_title("Navigation function (kappa = 2.3), the whole workspace")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.06), ncol=3, fontsize=7)
    zoom.set_xlim(window[0], window[1])
    zoom.set_ylim(window[2], window[3])
    zoom.set_title("Paper's gain K = 0.01: %d horizons around the start" % len(bnd))
    zoom.legend(loc="upper center", bbox_to_anchor=(0.5, -0.06), ncol=3, fontsize=7)
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(d, "fig3." + ext), dpi=150, bbox_inches="tight")
    plt.close(fig)

    # Fig. 4: the first two horizons with the tube mouths and their covers:
    # left the paper's centred hexagonal cover, right the refined one.
    fig, axes = plt.subplots(1, 2, figsize=(12, 6))
    for ax, prefix, title in ((axes[0], "paper_placement_", "centred hexagonal (paper's Fig. 4)"),
                              (axes[1], "", "refined (fewest balls)")):
        b = read(os.path.join(d, prefix + "boundaries.csv"))[:2]
        covers = by_horizon(read(os.path.join(d, prefix + "covers.csv")))
        t = by_horizon(read(os.path.join(d, prefix + "trajectory.csv")))
        n = by_horizon(read(os.path.join(d, prefix + "nominal.csv")))
        eps = meta["eps"]
        for k in (0, 1):
            ax.plot(t[k][:, 0], t[k][:, 1], "-", color="tab:red", lw=1.5, label="perturbed" if k == 0 else None)
            ax.plot(n[k][:, 0], n[k][:, 1], "--", color="tab:blue", lw=1.2, label="predicted" if k == 0 else None)
        p1 = (float(b[0]["predicted_x0"]), float(b[0]["predicted_x1"]))
        ax.add_patch(plt.Circle(p1, float(b[0]["tube_radius"]), fill=False, color="tab:green", lw=1.5,
                                label="R1 = %.4f" % float(b[0]["tube_radius"])))
        p2 = (float(b[1]["predicted_x0"]), float(b[1]["predicted_x1"]))
        ax.add_patch(plt.Circle(p2, float(b[1]["tube_radius"]), fill=False, color="k", lw=1.5,
                                label="R2 = %.4f" % float(b[1]["tube_radius"])))
        c = covers.get(1, np.zeros((0, 2)))
        for i, (cx, cy) in enumerate(c):
            ax.add_patch(plt.Circle((cx, cy), eps, fill=False, color="tab:purple", lw=0.7, alpha=0.8))
        ax.plot(c[:, 0], c[:, 1], ".", color="tab:purple", ms=4, label="%d centres, radius eps" % len(c))
        ax.plot([float(b[1]["chosen_x0"])], [float(b[1]["chosen_x1"])], "*", color="red", ms=10, label="chosen centre")
        ax.plot([float(b[1]["measured_x0"])], [float(b[1]["measured_x1"])], "x", color="k", ms=7, label="true state")
        r = float(b[1]["tube_radius"]) + eps
        ax.set_xlim(p2[0] - 1.15 * r, p2[0] + 1.15 * r)
        ax.set_ylim(p2[1] - 1.15 * r, p2[1] + 1.15 * r)
        ax.set_aspect("equal")
        ax.set_title(title)
        # Below the axes: inside, the legend hid circles of the cover.
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.06), ncol=3, fontsize=7)
    fig.suptitle("The first two control horizons from (%g, %g): tube mouths and their covers" % tuple(start))
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(d, "fig4." + ext), dpi=150, bbox_inches="tight")
    plt.close(fig)
    print("paper_example.py: wrote %s/fig3.{png,svg} and fig4.{png,svg}" % d)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
