# Copyright 2026 The spherecover Authors.
"""Drawing covers and closed loops with matplotlib (docs/python.md, "Plotting").

- ``plot_cover(cover, ax=None, ...)``: a 2-D cover as the ball, the eps-disks
  and the centres; a 3-D cover as its centres in a 3-D scatter inside the
  ball's wireframe, or projected on two coordinates (``dims``).
- ``plot_closed_loop(result, ax=None, ...)``: a ``ClosedLoopResult`` in the
  plane (or projected on two coordinates): the true trajectory, the nominal
  plans, the tube mouths at the horizon boundaries with the measured states
  and chosen centres, and optionally each mouth's cover and a ``SphereWorld``.

With a metric ``P`` (``Ball(..., P=P)``, ``RobustCoverMpc(..., P=P)``) the
balls are the ellipsoids ``(x - c)' P (x - c) <= r^2`` and are drawn as such;
a projection of one on two coordinates is the ellipse of the 2 x 2 block of
``P^-1`` (the shadow of the ellipsoid, not its section).

matplotlib is imported inside the functions, so that ``import spherecover``
works without it. Both functions return the axes they drew on; every artist
has a ``gid`` (``"ball"``, ``"eps-disks"``, ``"centers"``, ``"trajectory"``,
...) to find it by, and a label for ``ax.legend()``.
"""
import math
import numbers

import numpy as np

from ._spherecover import BallCover, ClosedLoopResult, SphereWorld

__all__ = ["plot_cover", "plot_closed_loop"]


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ImportError("spherecover.plot needs matplotlib (Debian: python3-matplotlib; "
                          "or pip install matplotlib)") from e
    return plt


def _check_ax(ax, three_d=None):
    """ax if it is a matplotlib Axes (a 3-D one if three_d is True, a 2-D one
    if False), else a TypeError or ValueError naming the argument."""
    from matplotlib.axes import Axes
    if not isinstance(ax, Axes):
        raise TypeError(f"ax: expected a matplotlib Axes (or None for a new figure), got {type(ax).__name__}")
    is_3d = getattr(ax, "name", "") == "3d"
    if three_d is True and not is_3d:
        raise ValueError("ax: a 3-D cover without dims needs 3-D axes (projection='3d'); "
                         "give dims=(i, j) to project it on a 2-D one")
    if three_d is False and is_3d:
        raise ValueError("ax: expected 2-D axes here, got 3-D ones (projection='3d')")
    return ax


def _check_dims(dims, n, name="dims"):
    """dims as a tuple of two distinct coordinate indices below n."""
    try:
        dims = tuple(dims)
    except TypeError:
        raise TypeError(f"{name}: expected two coordinate indices, such as (0, 1), got "
                        f"{type(dims).__name__}") from None
    if len(dims) != 2 or not all(isinstance(d, numbers.Integral) and not isinstance(d, bool) for d in dims):
        raise TypeError(f"{name}: expected two integer coordinate indices, such as (0, 1), got {dims!r}")
    if not all(0 <= d < n for d in dims) or dims[0] == dims[1]:
        raise ValueError(f"{name}: expected two distinct coordinate indices in [0, {n}), got {dims!r}")
    return tuple(int(d) for d in dims)


def _check_horizons(covers, count):
    """covers (an iterable of horizon indices) as a list, each in [0, count)."""
    try:
        chosen = list(covers)
    except TypeError:
        raise TypeError(f"covers: expected True, False or horizon indices (such as [0, 1]), got "
                        f"{type(covers).__name__}") from None
    for k in chosen:
        if not isinstance(k, numbers.Integral) or isinstance(k, bool):
            raise TypeError(f"covers: expected integer horizon indices, got {k!r}")
        if not 0 <= k < count:
            raise ValueError(f"covers: horizon index {k} is outside [0, {count}) (the result has {count} horizons)")
    return [int(k) for k in chosen]


def _check_style(kw, name):
    if kw is None:
        return {}
    if not isinstance(kw, dict):
        raise TypeError(f"{name}: expected a dict of matplotlib properties or None, got {type(kw).__name__}")
    return dict(kw)


def _shape(P, n, dims):
    """The matrix Q of the 2-D set {y : y' Q y <= r^2} that a ball of radius r
    in the norm |x|_P (the identity for None) shows on the coordinates dims:
    its shadow, Q = ((P^-1)[dims, dims])^-1."""
    if P is None:
        return None
    P = np.asarray(P, dtype=float)
    if len(dims) == n:
        return P[np.ix_(dims, dims)]
    return np.linalg.inv(np.linalg.inv(P)[np.ix_(dims, dims)])


def _ellipse(center, radius, Q, **kw):
    """A Circle (Q None) or the Ellipse {y : (y - c)' Q (y - c) <= radius^2}."""
    from matplotlib.patches import Circle, Ellipse
    if Q is None:
        return Circle(center, radius, **kw)
    w, v = np.linalg.eigh(Q)
    angle = math.degrees(math.atan2(v[1, 0], v[0, 0]))
    return Ellipse(center, 2.0 * radius / math.sqrt(w[0]), 2.0 * radius / math.sqrt(w[1]), angle=angle, **kw)


def _half_widths(radius, Q):
    """Half-widths along the two axes of the set drawn by _ellipse."""
    if Q is None:
        return np.array([radius, radius])
    return radius * np.sqrt(np.diag(np.linalg.inv(Q)))


def _include(ax, lower, upper):
    """Widens the data limits of ax to hold the box [lower, upper] and
    autoscales, so that the view holds it (with matplotlib's margins) and
    whatever was drawn on ax before."""
    ax.update_datalim(np.array([lower, upper]))
    ax.autoscale_view()


def _add_patches(ax, patches, label, **kw):
    """Adds patches as one PatchCollection (thousands of disks draw fast that
    way) with the properties kw. A legend has no handler for a
    PatchCollection, so the label goes on an empty line with a disk marker of
    the same colours instead (gid "<gid>-legend"); it has no data and leaves
    the limits alone."""
    from matplotlib.collections import PatchCollection
    collection = PatchCollection(patches, **kw)
    ax.add_collection(collection)
    if label:
        face, edge = kw.get("facecolor", "none"), kw.get("edgecolor", "k")
        ax.plot([], [], marker="o", linestyle="none", markersize=8, markerfacecolor=face, markeredgecolor=edge,
                alpha=kw.get("alpha"), label=label, gid=f"{kw.get('gid', 'patches')}-legend")
    return collection


def _sphere_mesh(center, radius, P, points=24):
    """The grid (x, y, z) of the sphere (or of the ellipsoid of P) of radius
    radius about center, for plot_wireframe."""
    u, v = np.meshgrid(np.linspace(0.0, 2.0 * math.pi, points), np.linspace(0.0, math.pi, points // 2 + 1))
    s = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])  # (3, rows, cols), |s| = 1
    if P is not None:
        # x = c + r L^-T s with P = L L' gives (x - c)' P (x - c) = r^2.
        L = np.linalg.cholesky(np.asarray(P, dtype=float))
        s = np.tensordot(np.linalg.inv(L.T), s, axes=1)
    return tuple(center[i] + radius * s[i] for i in range(3))


def plot_cover(cover, ax=None, *, dims=None, ball=True, disks=True, centers=True, color="C0",
               ball_kw=None, disk_kw=None, center_kw=None):
    """Draws a 2-D or 3-D ``BallCover`` and returns the axes.

    A 2-D cover: the ball B(c, R) (``gid="ball"``), the N eps-disks about the
    centres (one PatchCollection, ``gid="eps-disks"``) and the centres
    (``gid="centers"``), on equal axes whose limits hold the ball and the
    disks. A 3-D cover: the centres as a 3-D scatter inside the ball's
    wireframe on 3-D axes (a new ``projection="3d"`` one when ``ax`` is
    None); the eps-balls are not drawn there (N spheres hide one another).
    With ``dims=(i, j)`` a 3-D cover is drawn like a 2-D one, projected on
    coordinates i and j: the shadows of the ball and of its eps-balls.

    ax: matplotlib Axes (None: a new figure). ball, disks, centers: which
    parts to draw. color: of the disks and centres. ball_kw, disk_kw,
    center_kw: matplotlib properties that override the defaults of each part.
    Raises TypeError for a cover that is not a BallCover or a bad ``ax``, and
    ValueError for a cover of another dimension than 2 or 3.
    """
    if not isinstance(cover, BallCover):
        raise TypeError(f"cover: expected a spherecover.BallCover, got {type(cover).__name__}")
    n = cover.dim
    if n not in (2, 3):
        raise ValueError(f"cover: plot_cover draws 2-D and 3-D covers, got a {n}-D cover "
                         f"({cover.count} centres); project its centres yourself")
    ball_kw = _check_style(ball_kw, "ball_kw")
    disk_kw = _check_style(disk_kw, "disk_kw")
    center_kw = _check_style(center_kw, "center_kw")
    if dims is not None:
        dims = _check_dims(dims, n)
    elif n == 2:
        dims = (0, 1)
    plt = _pyplot()
    b, eps = cover.ball, cover.eps
    centres = np.asarray(cover.centers, dtype=float).reshape(-1, n)
    label = f"{cover.method} (N = {cover.count})"
    if dims is None:  # a 3-D cover on 3-D axes
        if ax is None:
            ax = plt.figure().add_subplot(projection="3d")
        _check_ax(ax, three_d=True)
        c = np.asarray(b.center, dtype=float)
        if ball:
            kw = dict(color="0.5", linewidth=0.4, alpha=0.6, label=f"ball (R = {b.radius:g})", gid="ball")
            kw.update(ball_kw)
            ax.plot_wireframe(*_sphere_mesh(c, b.radius, b.P), **kw)
        if centers:
            kw = dict(color=color, s=8, depthshade=True, label=f"centres: {label}", gid="centers")
            kw.update(center_kw)
            ax.scatter(centres[:, 0], centres[:, 1], centres[:, 2], **kw)
        # Half-widths of the ball along the axes: r sqrt((P^-1)_ii).
        half = b.radius * (np.ones(3) if b.P is None else np.sqrt(np.diag(np.linalg.inv(np.asarray(b.P, dtype=float)))))
        lower, upper = c - half, c + half
        if len(centres):  # a clipped cover has centres outside the ball
            lower, upper = np.minimum(lower, centres.min(axis=0)), np.maximum(upper, centres.max(axis=0))
        pad = 0.05 * float(np.max(upper - lower))
        ax.set_xlim(lower[0] - pad, upper[0] + pad)
        ax.set_ylim(lower[1] - pad, upper[1] + pad)
        ax.set_zlim(lower[2] - pad, upper[2] + pad)
        ax.set_box_aspect(tuple(upper - lower))
        return ax
    if ax is None:
        _, ax = plt.subplots()
    _check_ax(ax, three_d=False)
    Q = _shape(b.P, n, dims)
    c = np.asarray(b.center, dtype=float)[list(dims)]
    xy = centres[:, list(dims)]
    if ball:
        kw = dict(fill=False, edgecolor="k", linewidth=1.0, label=f"ball (R = {b.radius:g})", gid="ball")
        kw.update(ball_kw)
        ax.add_patch(_ellipse(c, b.radius, Q, **kw))
    if disks and len(xy):
        kw = dict(facecolor=color, edgecolor=color, alpha=0.25, linewidth=0.5, gid="eps-disks")
        kw.update(disk_kw)
        _add_patches(ax, [_ellipse(p, eps, Q) for p in xy], kw.pop("label", f"eps-disks: {label}"), **kw)
    if centers and len(xy):
        kw = dict(color=color, marker=".", linestyle="none", markersize=4, label="centres", gid="centers")
        kw.update(center_kw)
        ax.plot(xy[:, 0], xy[:, 1], **kw)
    lower, upper = c - _half_widths(b.radius, Q), c + _half_widths(b.radius, Q)
    if len(xy):
        reach = _half_widths(eps, Q)
        lower = np.minimum(lower, xy.min(axis=0) - reach)
        upper = np.maximum(upper, xy.max(axis=0) + reach)
    _include(ax, lower, upper)
    ax.set_aspect("equal")
    return ax


def plot_closed_loop(result, ax=None, *, world=None, dims=(0, 1), nominal=True, mouths=True,
                     covers=False, color="C0"):
    """Draws a ``ClosedLoopResult`` in the plane of two state coordinates and
    returns the axes.

    Always the true trajectory (``gid="trajectory"``) and its start; with
    ``nominal`` the nominal plan of every horizon (``gid="nominal"``); with
    ``mouths`` the tube mouth at each horizon boundary, the ball of radius
    ``tube_radius`` about the predicted state (a PatchCollection,
    ``gid="mouths"``), with the measured states (``gid="measured"``) and the
    chosen centres (``gid="chosen"``); with ``covers`` the cover of each
    mouth, the eps-disks about its centres (``gid="covers"``): True for every
    horizon, or the horizon indices k whose mouth at ``boundaries[k]`` to draw
    (``covers=[0, 1]``: the first two, as the paper's Fig. 3 zooms on). ``world``, a 2-D
    ``SphereWorld``, adds the workspace, the obstacles and the goal. With a
    metric P the mouths and disks are its ellipses (``result.metric_matrix``).

    ax: matplotlib Axes (None: a new figure). dims: the two state
    coordinates drawn, (0, 1) by default; a state of more than two
    coordinates is projected on them. Raises TypeError for a result that is
    not a ClosedLoopResult, a world that is not a SphereWorld, or a bad
    ``ax``; ValueError for a 1-D state, a world of another dimension or a
    ``dims`` outside the state.
    """
    if not isinstance(result, ClosedLoopResult):
        raise TypeError(f"result: expected a spherecover.ClosedLoopResult (from run_closed_loop), "
                        f"got {type(result).__name__}")
    times, states = result.trajectory
    states = np.asarray(states, dtype=float)
    n = states.shape[1] if states.ndim == 2 else 0
    if n < 2:
        raise ValueError(f"result: plot_closed_loop draws states of two or more coordinates, got {n}")
    if len(states) == 0:
        raise ValueError("result: the trajectory is empty")
    dims = _check_dims(dims, n)
    if world is not None:
        if not isinstance(world, SphereWorld):
            raise TypeError(f"world: expected a spherecover.SphereWorld or None, got {type(world).__name__}")
        if world.dim != 2:
            raise ValueError(f"world: plot_closed_loop draws a 2-D SphereWorld, got a {world.dim}-D one")
        if n != 2:
            raise ValueError(f"world: a 2-D SphereWorld needs 2-D states, got {n}-D ones")
    horizons = result.horizons
    if covers is True:
        chosen_horizons = list(range(len(horizons)))
    elif covers is False or covers is None:
        chosen_horizons = []
    else:
        chosen_horizons = _check_horizons(covers, len(horizons))
    plt = _pyplot()
    if ax is None:
        _, ax = plt.subplots()
    _check_ax(ax, three_d=False)
    Q = _shape(result.metric_matrix, n, dims)
    d = list(dims)
    lower, upper = states[:, d].min(axis=0), states[:, d].max(axis=0)
    if world is not None:
        wc = np.asarray(world.workspace_center, dtype=float)
        ax.add_patch(_ellipse(wc, world.workspace_radius, None, fill=False, edgecolor="k", linewidth=1.0,
                              label="workspace", gid="workspace"))
        obstacles = [_ellipse(np.asarray(oc, dtype=float), r, None) for oc, r in world.obstacles]
        if obstacles:
            _add_patches(ax, obstacles, "obstacles", facecolor="0.6", edgecolor="0.4", gid="obstacles")
        ax.plot(*np.asarray(world.goal, dtype=float), "k*", markersize=10, label="goal", gid="goal")
        lower = np.minimum(lower, wc - world.workspace_radius)
        upper = np.maximum(upper, wc + world.workspace_radius)
    if nominal:
        for i, h in enumerate(result.horizons):
            x = np.asarray(h.nominal, dtype=float)
            if len(x):
                ax.plot(x[:, d[0]], x[:, d[1]], "r-", linewidth=0.6, label="nominal" if i == 0 else None,
                        gid="nominal")
    if chosen_horizons:
        disks = [_ellipse(np.asarray(p, dtype=float)[d], result.eps, Q)
                 for k in chosen_horizons for p in np.asarray(horizons[k].cover_centers, dtype=float)]
        if disks:
            _add_patches(ax, disks, f"covers (eps = {result.eps:g})", facecolor="g", edgecolor="g", alpha=0.15,
                         linewidth=0.4, gid="covers")
    boundaries = result.boundaries
    if mouths and len(boundaries):
        predicted = np.array([np.asarray(b.predicted, dtype=float)[d] for b in boundaries])
        radii = np.array([b.tube_radius for b in boundaries])
        _add_patches(ax, [_ellipse(p, r, Q) for p, r in zip(predicted, radii)], "tube mouths", facecolor="none",
                     edgecolor="m", linewidth=0.6, gid="mouths")
        measured = np.array([np.asarray(b.measured, dtype=float)[d] for b in boundaries])
        chosen = np.array([np.asarray(b.chosen_center, dtype=float)[d] for b in boundaries])
        ax.plot(measured[:, 0], measured[:, 1], "o", color=color, markersize=3, label="measured", gid="measured")
        ax.plot(chosen[:, 0], chosen[:, 1], "r*", markersize=5, label="chosen centres", gid="chosen")
        reach = np.array([_half_widths(r, Q) for r in radii])
        lower = np.minimum(lower, (predicted - reach).min(axis=0))
        upper = np.maximum(upper, (predicted + reach).max(axis=0))
    ax.plot(states[:, d[0]], states[:, d[1]], "-", color=color, linewidth=1.2, label="true", gid="trajectory")
    ax.plot(states[0, d[0]], states[0, d[1]], "ko", markersize=4, label="start", gid="start")
    _include(ax, lower, upper)
    ax.set_aspect("equal")
    ax.set_xlabel(f"x{d[0]}")
    ax.set_ylabel(f"x{d[1]}")
    return ax
