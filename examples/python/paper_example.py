# Copyright 2026 The spherecover Authors.
"""The paper's Sec. V example from Python, notebook style (``# %%`` cells).

A planar single integrator xdot = u + Delta in the unit disk with one obstacle
of radius 0.1 at (0.2, 0.3); u = -K grad phi (Rimon-Koditschek navigation
function, kappa = 2.3, K = 0.01); Delta = 0.1 sin(x0 - x), mu = 0.1, L = 3,
delta = 0.1; eps = R1, so that the first tube mouth needs no cover.

It reproduces R1 = 0.0117, R2 = 0.0275 and N = 13 (the paper's centred
hexagonal cover), then fewer centres with the optimised placement and with
refinement, runs the robust cover MPC twice -- with the system and the law in
C++, and with both written in Python below -- reports the slowdown of the
Python-defined system per horizon, and draws a Fig. 3-like plot.

    PYTHONPATH=build/lib/python MPLBACKEND=Agg /usr/bin/python3 \
        examples/python/paper_example.py --out fig3.png [--horizons 100]
"""
# %% Set-up
import argparse
import time

import numpy as np

import spherecover as sc

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="paper_example_fig3.png", help="figure file (PNG, SVG, PDF)")
parser.add_argument("--horizons", type=int, default=100, help="control horizons of each closed loop")
parser.add_argument("--threads", type=int, default=1,
                    help="controller threads (0: all cores; 1 suits Python callbacks, which take the GIL in turn)")
args = parser.parse_args()

KAPPA, K, MU, L, DELTA = 2.3, 0.01, 0.1, 3.0, 0.1
X0 = np.array([0.4, 0.6])
world = sc.SphereWorld.paper_example()
print(world.brief_report())

# %% Tubes (Theorem 1 and (8))
R1 = sc.tube_radius(0.0, MU, L, DELTA)  # the first mouth, from an exactly known start
eps = R1  # "Let eps = 0.0117, so that the first ball need not be covered"
R2 = sc.steady_state_bound(eps, MU, L, DELTA)  # every later mouth
print(f"R1 = {R1:.6f} (paper 0.0117), R2 = {R2:.6f} (paper 0.0275)")
assert abs(R1 - 0.0117) < 5e-5 and abs(R2 - 0.0275) < 1e-4

# %% Covers of the second mouth B(0, R2) at eps
# The controller covers B(0, R2/eps) at 1 once and scales; the cache below is
# shared with both controllers, so the timing comparison measures the plans.
cache = sc.CoverCache()
covers = {kind: cache.get(2, R2 / eps, kind, "A2*", 1) for kind in ("centered", "optimized", "refined")}
for kind, c in covers.items():
    print(f"N {kind:9s} = {c.count:2d}  certificate {c.certificate.kind}, "
          f"largest gap {c.certificate.max_gap * eps:.6f} <= eps = {eps:.6f}")
assert covers["centered"].count == 13  # the paper's Fig. 4
assert covers["optimized"].count < 13 and covers["refined"].count < covers["optimized"].count
# The same centred cover, built directly at the paper's scale:
assert sc.lattice_cover(radius=R2, eps=eps, dim=2, lattice="hexagonal").count == 13


# %% The system and the nominal policy, written in Python
def f(x, u):
    """The single integrator xdot = u."""
    return u


def f_jacobian(x, u):
    return np.zeros((2, 2)), np.eye(2)


def grad_phi(x):
    """grad phi of the sphere-world navigation function, in numpy."""
    gamma = np.sum((x - world.goal) ** 2)
    betas = [world.workspace_radius ** 2 - np.sum((x - world.workspace_center) ** 2)]
    grads = [-2.0 * (x - world.workspace_center)]
    for c, r in world.obstacles:
        betas.append(np.sum((x - c) ** 2) - r * r)
        grads.append(2.0 * (x - c))
    beta = np.prod(betas)
    grad_beta = sum(g * np.prod(betas[:j] + betas[j + 1:]) for j, g in enumerate(grads))
    s = gamma ** KAPPA + beta
    return s ** (-1.0 / KAPPA - 1.0) * (beta * 2.0 * (x - world.goal) - gamma / KAPPA * grad_beta)


def law(x):
    """u = -K grad phi."""
    return -K * grad_phi(x)


py_policy = sc.FeedbackPolicy(sc.System("single integrator (Python)", 2, 2, f, MU, jacobian=f_jacobian),
                              law, DELTA / 20, name="u = -K grad phi (Python)")
cpp_policy = sc.FeedbackPolicy(sc.single_integrator(2, MU), sc.navigation_feedback_law(world, KAPPA, K),
                               DELTA / 20, name="u = -K grad phi (C++)")


# %% The robust cover MPC, in C++ and in Python, in the same run
def closed_loop(policy, cover):
    mpc = sc.RobustCoverMpc(policy, delta=DELTA, eps=eps, lipschitz=L, cover=cover, lattice="A2*",
                            threads=args.threads, cover_cache=cache)
    start = time.perf_counter()
    res = sc.run_closed_loop(mpc, sc.paper_perturbation(X0, 0.1), X0, horizons=args.horizons, world=world)
    return res, (time.perf_counter() - start) / max(1, len(res.boundaries))


results = {}
for name, policy in (("C++", cpp_policy), ("Python", py_policy)):
    res, wall = closed_loop(policy, "refined")
    plans = res.mean_compute_seconds
    results[name] = (res, wall, plans)
    print(f"{name:6s}: {len(res.boundaries)} horizons, {res.violations} violations, "
          f"max deviation {res.max_boundary_deviation:.5f} <= {res.steady_bound:.5f}, "
          f"N = {res.boundaries[1].n_centers if len(res.boundaries) > 1 else 1}; per horizon: "
          f"wall {wall * 1e3:.3f} ms (plans {plans * 1e3:.3f} ms + plant simulation)")
    assert res.violations == 0 and res.max_boundary_deviation <= res.steady_bound
(cpp, cpp_wall, cpp_plans), (py, py_wall, py_plans) = results["C++"], results["Python"]
assert np.allclose(cpp.final_state, py.final_state, atol=1e-8), "the two systems must give the same loop"
print(f"slowdown of the Python-defined system: x{py_wall / cpp_wall:.1f} per horizon (wall), "
      f"x{py_plans / cpp_plans:.1f} for the N plans of a horizon")
centred, _ = closed_loop(cpp_policy, "centered")  # the paper's own placement (Fig. 4)
print(f"paper placement: N = {centred.boundaries[1].n_centers if len(centred.boundaries) > 1 else 1}, "
      f"max deviation {centred.max_boundary_deviation:.5f}")

# %% Fig. 3: contours of phi, the true and nominal trajectories, the first covers
import matplotlib.pyplot as plt  # noqa: E402  (headless: MPLBACKEND=Agg)

g = np.linspace(-1.0, 1.0, 201)
X, Y = np.meshgrid(g, g)
pts = np.column_stack([X.ravel(), Y.ravel()])
free = np.linalg.norm(pts - world.workspace_center, axis=1) < world.workspace_radius - 1e-9
for c, r in world.obstacles:
    free &= np.linalg.norm(pts - c, axis=1) > r + 1e-9
phi = np.full(len(pts), np.nan)
phi[free] = sc.navigation_function(world, KAPPA, pts[free])

fig, (ax, zoom) = plt.subplots(1, 2, figsize=(11, 5.2))
for a in (ax, zoom):
    a.contour(X, Y, phi.reshape(X.shape), levels=20, linewidths=0.6, cmap="viridis")
    a.add_patch(plt.Circle(world.workspace_center, world.workspace_radius, fill=False, color="k"))
    for c, r in world.obstacles:
        a.add_patch(plt.Circle(c, r, color="0.6"))
    t, x = cpp.trajectory
    a.plot(x[:, 0], x[:, 1], "b-", lw=1.2, label="true (C++ system)")
    t, x = py.trajectory
    a.plot(x[:, 0], x[:, 1], "c--", lw=1.0, label="true (Python system)")
    for i, h in enumerate(cpp.horizons):
        a.plot(h.nominal[:, 0], h.nominal[:, 1], "r-", lw=0.6, label="nominal" if i == 0 else None)
    a.plot(*world.goal, "k*", ms=10)
    a.plot(*X0, "ko", ms=4)
    a.set_aspect("equal")
ax.set_xlim(-1.05, 1.05)
ax.set_ylim(-1.05, 1.05)
ax.set_title("Sec. V: contours of phi and the closed loop")
ax.legend(loc="lower left", fontsize=8)
# The zoom: the first two tube mouths, their covers and the chosen centres.
b = cpp.boundaries
for k in range(min(2, len(b))):
    zoom.add_patch(plt.Circle(b[k].predicted, b[k].tube_radius, fill=False, color="m"))
    centres = cpp.horizons[k].cover_centers if k < len(cpp.horizons) else np.empty((0, 2))
    for c in centres:
        zoom.add_patch(plt.Circle(c, eps, fill=False, color="g", lw=0.5))
    zoom.plot(b[k].chosen_center[0], b[k].chosen_center[1], "r*", ms=9)
c0 = b[0].predicted if b else X0
zoom.set_xlim(c0[0] - 0.045, c0[0] + 0.045)
zoom.set_ylim(c0[1] - 0.045, c0[1] + 0.045)
zoom.set_title(f"first mouths: N = 1, then {b[1].n_centers if len(b) > 1 else '-'} (refined)")
fig.tight_layout()
fig.savefig(args.out, dpi=120)
print(f"wrote {args.out}")
