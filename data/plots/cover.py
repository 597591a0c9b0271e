#!/usr/bin/python3
"""A picture of a 2-D or 3-D cover, from a cover file (`spherecover cover --plot`).

Usage: cover.py COVER.json OUT.svg|OUT.png
Reads a spherecover-cover/1 file and draws the ball B(c, R) (an ellipse when
the file gives a norm P) with its N covering balls of radius eps:
  2-D: the plane, each covering ball drawn as its boundary;
  3-D: the three coordinate projections (x1-x2, x1-x3, x2-x3) side by side.
       The projection of a ball (or an ellipsoid) onto a coordinate plane is
       a disk (an ellipse) of the same radius, so each panel shows the
       shadows of the N balls over the shadow of B(c, R); a point of the
       plane covered in a panel need not be covered in space.
The title gives N, R, eps, the method and the certificate. The figure's
format follows OUT's extension. Uses Debian's python3-matplotlib and
python3-numpy; computes nothing but the drawing.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def boundary(center, radius, shape, steps=180):
    """Points of {x : (x - c)' S^-1 (x - c) = radius^2} for the 2 x 2 shape S
    (the identity for a disk; the projected inverse metric for an ellipse)."""
    t = np.linspace(0.0, 2.0 * np.pi, steps)
    circle = np.vstack([np.cos(t), np.sin(t)])
    root = np.linalg.cholesky(shape)
    return center[:, None] + radius * root @ circle


def main():
    if len(sys.argv) != 3:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        cover = json.load(f)
    dim = int(cover["dim"])
    if dim not in (2, 3):
        print(f"cover.py: draws 2-D and 3-D covers, this one is {dim}-D", file=sys.stderr)
        return 2
    c = np.array(cover["ball_center"], dtype=float)
    radius = float(cover["radius"])
    eps = float(cover["eps"])
    centers = np.array(cover["centers"], dtype=float).reshape(-1, dim)
    norm = cover.get("norm", "euclidean")
    # The covering balls and the ball are {x : |x - c|_P <= r}; their shadow on
    # the plane of coordinates (i, j) is the ellipse of the (i, j) block of P^-1.
    inverse = np.eye(dim) if norm == "euclidean" else np.linalg.inv(np.array(norm["P"], dtype=float))
    planes = [(0, 1)] if dim == 2 else [(0, 1), (0, 2), (1, 2)]
    fig, axes = plt.subplots(1, len(planes), figsize=(5.2 * len(planes), 5.2), squeeze=False)
    for ax, (i, j) in zip(axes[0], planes):
        shape = inverse[np.ix_([i, j], [i, j])]
        for p in centers:
            x, y = boundary(p[[i, j]], eps, shape)
            ax.fill(x, y, color="tab:blue", alpha=0.08, linewidth=0)
            ax.plot(x, y, color="tab:blue", linewidth=0.6)
        ax.plot(centers[:, i], centers[:, j], ".", color="tab:blue", markersize=3)
        x, y = boundary(c[[i, j]], radius, shape, steps=360)
        ax.plot(x, y, color="black", linewidth=1.4)
        ax.set_aspect("equal")
        ax.set_xlabel(f"x{i + 1}")
        ax.set_ylabel(f"x{j + 1}")
        if dim == 3:
            ax.set_title(f"projection onto x{i + 1}-x{j + 1}", fontsize=10)
    cert = cover.get("certificate", {})
    gap = cert.get("max_gap")
    kind = cert.get("kind", "none")
    covered = "covered" if cert.get("covered") else "not shown covered"
    # In the title, not a legend, so that nothing hides a ball.
    fig.suptitle(f"{len(centers)} balls of radius {eps:.6g} over B(c, R) (black), R = {radius:.6g} "
                 f"({cover.get('method', 'file')});\n"
                 f"certificate {kind}: {covered}" + (f", largest gap {gap:.6g}" if gap is not None else ""),
                 fontsize=10, y=1.03)
    fig.savefig(sys.argv[2], dpi=130, bbox_inches="tight")
    return 0


if __name__ == "__main__":
    sys.exit(main())
