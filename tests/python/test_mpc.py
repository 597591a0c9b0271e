# Copyright 2026 The spherecover Authors.
"""The robust cover MPC with a system and a feedback law defined in Python.

The paper's Sec. V: xdot = u + Delta, u = -K grad phi (K = 0.01, kappa = 2.3),
Delta = 0.1 sin(x0 - x), mu = 0.1, L = 3, delta = 0.1, eps = R1. The same run
with the C++ system and law is the oracle for the Python one.
"""
import threading
import unittest

import numpy as np

import spherecover as sc

KAPPA, K, MU, L, DELTA = 2.3, 0.01, 0.1, 3.0, 0.1
X0 = np.array([0.4, 0.6])


def nav_gradient(world, kappa, x):
    """grad phi of Rimon & Koditschek (1992) in numpy (the paper's phi)."""
    x = np.asarray(x, dtype=float)
    gamma = np.sum((x - world.goal) ** 2)
    grads = [-2.0 * (x - world.workspace_center)]
    betas = [world.workspace_radius ** 2 - np.sum((x - world.workspace_center) ** 2)]
    for c, r in world.obstacles:
        betas.append(np.sum((x - c) ** 2) - r * r)
        grads.append(2.0 * (x - c))
    beta = np.prod(betas)
    grad_beta = sum(g * np.prod(betas[:j] + betas[j + 1:]) for j, g in enumerate(grads))
    s = gamma ** kappa + beta
    return s ** (-1.0 / kappa - 1.0) * (beta * 2.0 * (x - world.goal) - gamma / kappa * grad_beta)


def python_system():
    return sc.System("single integrator (Python)", 2, 2, lambda x, u: u, mu=MU,
                     jacobian=lambda x, u: (np.zeros((2, 2)), np.eye(2)))


def run(policy, horizons, threads=2, cache=None):
    eps = sc.tube_radius(0.0, MU, L, DELTA)
    mpc = sc.RobustCoverMpc(policy, delta=DELTA, eps=eps, lipschitz=L, cover="optimized", lattice="A2*",
                            threads=threads, cover_cache=cache)
    world = sc.SphereWorld.paper_example()
    return mpc, sc.run_closed_loop(mpc, sc.paper_perturbation(X0, 0.1), X0, horizons=horizons, world=world)


class MpcTest(unittest.TestCase):
    def setUp(self):
        self.world = sc.SphereWorld.paper_example()

    def test_numpy_gradient_matches_library(self):
        pts = self.world.sample_admissible(20, margin=0.01, seed=3)
        lib = sc.navigation_gradient(self.world, KAPPA, pts)
        ours = np.array([nav_gradient(self.world, KAPPA, p) for p in pts])
        np.testing.assert_allclose(ours, lib, rtol=1e-10, atol=1e-13)

    def test_python_system_runs_without_violations(self):
        world = self.world
        policy = sc.FeedbackPolicy(python_system(), lambda x: -K * nav_gradient(world, KAPPA, x), DELTA / 20,
                                   name="u = -K grad phi (Python)")
        cache = sc.CoverCache()
        mpc, res = run(policy, horizons=4, cache=cache)
        self.assertEqual(len(res.boundaries), 4)
        self.assertEqual(res.violations, 0)
        self.assertLessEqual(res.max_boundary_deviation, res.steady_bound)
        self.assertAlmostEqual(res.steady_bound, 0.027404, delta=1e-6)
        self.assertEqual(res.boundaries[0].n_centers, 1)  # the first mouth, R1 = eps, is its own cover
        self.assertEqual(res.boundaries[1].n_centers, 12)  # optimised hexagonal placement
        self.assertLessEqual(max(b.chosen_distance for b in res.boundaries), mpc.steady_bound)
        self.assertEqual(res.collisions, 0)
        # The same loop with the C++ system and law: the same trajectory.
        cpp = sc.FeedbackPolicy(sc.single_integrator(2, MU), sc.navigation_feedback_law(world, KAPPA, K), DELTA / 20)
        _, ref = run(cpp, horizons=4, cache=cache)
        np.testing.assert_allclose(res.final_state, ref.final_state, atol=1e-9)
        t, x = res.trajectory
        self.assertEqual(x.shape[1], 2)
        self.assertEqual(len(t), len(x))

    def test_nan_never_passes_silently(self):
        # A claimed bound of NaN or -1 would pass every comparison with it.
        g = lambda t, x, u: np.zeros(2)
        for bad in (float("nan"), -1.0, float("inf")):
            with self.assertRaisesRegex(sc.InvalidArgumentError, "bound: must be a finite number >= 0"):
                sc.Perturbation(g, bad)
        with self.assertRaisesRegex(sc.InvalidArgumentError, "lipschitz"):
            sc.Perturbation(g, 0.1, lipschitz=-2.0)
        # A plant whose state turns NaN in the second horizon: an error that
        # carries the partial result, or with on_failure='return' the
        # result marked simulation_failed; never a normal return.
        policy = sc.FeedbackPolicy(python_system(), lambda x: -K * nav_gradient(self.world, KAPPA, x), DELTA / 20)
        eps = sc.tube_radius(0.0, MU, L, DELTA)
        mpc = sc.RobustCoverMpc(policy, delta=DELTA, eps=eps, lipschitz=L, cover="optimized", lattice="A2*",
                                threads=1)
        poison = sc.Perturbation(lambda t, x, u: np.full(2, np.nan) if t > 1.5 * DELTA else np.zeros(2), MU)
        with self.assertRaises(sc.SimulationError) as cm:
            sc.run_closed_loop(mpc, poison, X0, horizons=5)
        self.assertTrue(issubclass(sc.SimulationError, RuntimeError))
        self.assertIn("horizon 2", str(cm.exception))
        self.assertEqual(cm.exception.result.ending, "simulation_failed")
        self.assertEqual(len(cm.exception.result.boundaries), 1)
        res = sc.run_closed_loop(mpc, poison, X0, horizons=5, on_failure="return")
        self.assertEqual(res.ending, "simulation_failed")
        self.assertIn('"ending": "simulation_failed"', res.json())
        with self.assertRaises(sc.SimulationError):
            sc.simulate(python_system(), lambda t, x: np.zeros(2), poison, X0, 0.0, 1.0)
        self.assertEqual(sc.simulate(python_system(), lambda t, x: np.zeros(2), poison, X0, 0.0, 1.0,
                                     on_failure="return").termination, "non-finite state")
        with self.assertRaisesRegex(sc.InvalidArgumentError, "on_failure"):
            sc.run_closed_loop(mpc, poison, X0, horizons=5, on_failure="ignore")
        self.assertEqual(sc.run_closed_loop(mpc, sc.zero_perturbation(), X0, horizons=2).ending, "completed")

    def test_exception_from_worker_threads(self):
        # The law raises on some calls: the controller plans on its pool
        # threads (which take the GIL to call it), and the exception must
        # come back here unchanged, without a deadlock.
        calls = []

        class LawError(RuntimeError):
            pass

        def law(x):
            calls.append(1)
            if len(calls) > 30:
                raise LawError("law failed")
            return -K * nav_gradient(self.world, KAPPA, x)

        policy = sc.FeedbackPolicy(python_system(), law, DELTA / 20)
        eps = sc.tube_radius(0.0, MU, L, DELTA)
        mpc = sc.RobustCoverMpc(policy, delta=DELTA, eps=eps, lipschitz=L, cover="optimized", lattice="A2*",
                                threads=2)
        with self.assertRaises(LawError):
            mpc.reset(X0)
            for _ in range(3):
                mpc.boundary(mpc.predicted)

    def test_finite_difference_jacobian(self):
        system = sc.System("fd", 2, 1, lambda x, u: np.array([x[1], -np.sin(x[0]) + u[0]]), mu=0.0)
        f, A, B = system.linearize([0.3, -0.2], [0.5])
        np.testing.assert_allclose(f, [-0.2, -np.sin(0.3) + 0.5], rtol=1e-15)
        np.testing.assert_allclose(A, [[0.0, 1.0], [-np.cos(0.3), 0.0]], atol=1e-9)
        np.testing.assert_allclose(B, [[0.0], [1.0]], atol=1e-9)

    def test_lipschitz_of_python_field(self):
        world = self.world
        est = sc.estimate_lipschitz(lambda x: -K * nav_gradient(world, KAPPA, x), world, margin=0.05, samples=200,
                                    seed=1, ascent_starts=2, ascent_iterations=20)
        ref = sc.estimate_lipschitz(sc.navigation_feedback_law(world, KAPPA, K), world, margin=0.05, samples=200,
                                    seed=1, ascent_starts=2, ascent_iterations=20)
        self.assertEqual(est.kind, "estimated")
        self.assertAlmostEqual(est.value, ref.value, delta=1e-4 * ref.value)

    def test_in_horizon_exceedances_and_what_the_run_assumed(self):
        # x' = a x (u = a x on x' = u) told L = 0.9 a, with g = mu e / |e| outward from the exact
        # nominal c e^{a s}: every boundary is a violation, so every horizon starts exactly and
        # the excess at s is mu ((e^{a s} - 1) / a - (e^{b s} - 1) / b) at every point inside
        # (closed form; tests/mpc/in_horizon_test.cc).
        import json
        a, mu, delta, eps = 0.5, 0.05, 0.2, 0.02
        b = 0.9 * a
        policy = sc.FeedbackPolicy(sc.single_integrator(2, mu), lambda x: a * np.asarray(x), 0.05,
                                   jacobian=lambda x: a * np.eye(2))
        mpc = sc.RobustCoverMpc(policy, delta=delta, eps=eps, lipschitz=b, cover="centered", lattice="A2*",
                                threads=1)

        def outward(t, x, u):
            c = mpc.current_plan.start
            e = x - c * np.exp(a * (t - mpc.horizon_start))
            n = np.linalg.norm(e)
            return mu * (c / np.linalg.norm(c) if n < 1e-14 else e / n)

        g = sc.Perturbation(outward, bound=mu, name="outward")
        res = sc.run_closed_loop(mpc, g, [0.8, -0.6], horizons=3, log_covers=False, monitor_points_per_horizon=4)
        self.assertEqual(res.violations, 3)
        self.assertGreaterEqual(res.in_horizon_checks, 3 * 4)
        self.assertEqual(res.in_horizon_exceedance_count, res.in_horizon_checks)
        self.assertEqual(res.in_horizon_exceeded_horizons, 3)
        records = res.in_horizon_exceedances
        self.assertEqual(len(records), res.in_horizon_checks)
        for r in records:
            t0 = res.horizons[r.horizon].t0
            self.assertTrue(t0 < r.time < t0 + delta)
            s = r.elapsed
            self.assertAlmostEqual(s, r.time - t0, delta=1e-15)
            self.assertAlmostEqual(r.excess, mu * (np.expm1(a * s) / a - np.expm1(b * s) / b), delta=1e-9)
            self.assertTrue(r.exceeded)
            self.assertGreater(r.excess, r.tolerance)
            self.assertEqual(r.measured.shape, (2,))
        # What the run assumed, in the result and its JSON.
        want = {"lipschitz": b, "lipschitz_kind": "given", "tube_rate": b, "eps": eps, "eps0": 0.0,
                "delta": delta, "mu": mu, "cover": "centered", "lattice": "A2*", "metric": "euclidean"}
        summary = json.loads(res.json(True))
        for key, value in want.items():
            self.assertEqual(getattr(res, key), value, key)
            self.assertEqual(summary[key], value, key)
        self.assertEqual(summary["in_horizon_exceedance_count"], len(records))
        self.assertEqual(summary["in_horizon_exceedances"][0]["time"], records[0].time)
        self.assertTrue(res.csv("exceedances").startswith("horizon,t,elapsed,deviation,tube_radius,excess,"))
        # The controller's own check; bad measurements are refused, naming the argument.
        mpc.reset([0.8, -0.6], 1.0)
        rec = mpc.monitor(1.1, mpc.current_plan.start * np.exp(a * 0.1))  # the exact nominal state
        self.assertFalse(rec.exceeded)
        self.assertAlmostEqual(rec.elapsed, 0.1, delta=1e-15)
        self.assertLess(rec.deviation, 1e-9)
        self.assertEqual(mpc.monitored, 1)
        with self.assertRaisesRegex(sc.InvalidArgumentError, "t = "):
            mpc.monitor(1.5, [0.8, -0.6])
        with self.assertRaisesRegex(sc.InvalidArgumentError, "measured"):
            mpc.monitor(1.1, [0.8, float("nan")])
        with self.assertRaisesRegex(sc.InvalidArgumentError, "measured"):
            mpc.monitor(1.1, [0.8, -0.6, 0.0])

    def test_metric_tube(self):
        # Tubes in |x|_P (docs/theory.md, 1b). The loop x' = A x with the non-normal A = [[-1, 10],
        # [0, -1]] and P from A'P + PA = -I (solved here by its Kronecker form): mu_2(A) = 4, while
        # mu_P(A) = -1 / (2 lambda_max(P)) < 0 (closed form: <A v, v>_P = -|v|^2 / 2), the largest
        # generalised eigenvalue of ((PA + A'P)/2, P), which numpy computes as an oracle.
        A = np.array([[-1.0, 10.0], [0.0, -1.0]])
        K = np.kron(np.eye(2), A.T) + np.kron(A.T, np.eye(2))
        P = np.linalg.solve(K, -np.eye(2).reshape(-1, order="F")).reshape(2, 2, order="F")
        P = 0.5 * (P + P.T)
        self.assertLess(np.abs(A.T @ P + P @ A + np.eye(2)).max(), 1e-12)
        lambda_min, lambda_max = np.linalg.eigvalsh(P)
        rate = -0.5 / lambda_max
        region = sc.Region.ball([0.2, -0.1], 0.5)
        field = lambda x: A @ np.asarray(x)  # differentiated by finite differences
        l = sc.estimate_one_sided_lipschitz(field, region, samples=8, ascent_starts=0, metric=P)
        generalised = np.linalg.eigvals(np.linalg.solve(P, 0.5 * (P @ A + A.T @ P))).real.max()
        self.assertAlmostEqual(l.value, generalised, delta=1e-6)
        self.assertAlmostEqual(l.value, rate, delta=1e-6)
        self.assertEqual(l.norm, "P")
        np.testing.assert_array_equal(l.metric, P)
        euclidean = sc.estimate_one_sided_lipschitz(field, region, samples=8, ascent_starts=0)
        self.assertAlmostEqual(euclidean.value, 4.0, delta=1e-6)
        self.assertIsNone(euclidean.metric)
        L = sc.estimate_lipschitz(field, region, samples=8, ascent_starts=0, metric=P)
        induced = np.sqrt(np.linalg.eigvals(np.linalg.solve(P, A.T @ P @ A)).real.max())
        self.assertAlmostEqual(L.value, induced, delta=1e-6 * induced)

        # The controller: x' = u under u = A x, eps = 0.05, mu = 0.02, delta = 0.1, and an outward
        # disturbance of P-norm 0.99 mu from the exact nominal e^{-s} (I + s N) x(t_k) (a small
        # offset along P's top eigenvector fixes its direction at an exact start).
        mu, eps, delta = 0.02, 0.05, 0.1
        policy = sc.FeedbackPolicy(sc.single_integrator(2, mu), lambda x: A @ np.asarray(x), 0.01,
                                   jacobian=lambda x: A)
        options = dict(delta=delta, eps=eps, lipschitz=10.1, cover="optimized", lattice="A2*",
                       threads=1)
        mpc = sc.RobustCoverMpc(policy, tube_rate=rate, metric=P, **options)
        np.testing.assert_array_equal(mpc.metric, P)
        top = np.linalg.eigh(P)[1][:, 1] * 1e-6

        def outward(t, x, u):
            s = t - mpc.horizon_start
            w = x - np.exp(-s) * (np.array([[1.0, 10.0 * s], [0.0, 1.0]]) @ mpc.current_plan.start) + top
            return 0.99 * mu * w / np.sqrt(w @ P @ w)

        g = sc.Perturbation(outward, bound=mu / np.sqrt(lambda_min), name="outward in P")
        res = sc.run_closed_loop(mpc, g, [0.8, -0.4], horizons=20, log_covers=False)
        self.assertEqual(res.violations, 0)
        self.assertEqual(res.in_horizon_exceedance_count, 0)
        for b in res.boundaries:
            e = b.measured - b.predicted
            self.assertAlmostEqual(b.deviation, np.sqrt(e @ P @ e), delta=1e-12)
        self.assertEqual(res.metric, "P")
        np.testing.assert_array_equal(res.metric_matrix, P)
        import json
        summary = json.loads(res.json())
        self.assertEqual(summary["metric"], "P")
        np.testing.assert_array_equal(np.array(summary["metric_matrix"]), P)
        # The steady mouth's cover is an ellipsoid cover in P, verified exactly, with the N of the
        # Euclidean ball of the same R / eps, and fewer centres than the Euclidean rate needs.
        cover = mpc.next_cover
        np.testing.assert_array_equal(cover.ball.P, P)
        cert = sc.verify_cover(cover)
        self.assertEqual(cert.kind, "exact")
        self.assertTrue(cert.covered)
        same = sc.RobustCoverMpc(policy, tube_rate=rate, **options)
        same.reset([0.8, -0.4])
        same.boundary(same.predicted)
        self.assertEqual(same.next_cover.centers.shape[0], cover.centers.shape[0])
        wide = sc.RobustCoverMpc(policy, tube_rate=4.0, **options)
        wide.reset([0.8, -0.4])
        wide.boundary(wide.predicted)
        self.assertLess(cover.centers.shape[0], wide.next_cover.centers.shape[0])
        self.assertIsNone(wide.metric)

        # Bad metrics, refused with errors naming metric.
        bad = [np.eye(3), np.eye(2)[:1], np.array([1.0, 1.0]), np.array([[1.0, 0.0], [0.0, np.nan]]),
               np.array([[2.0, 0.5], [0.4, 1.0]]), np.array([[1.0, 2.0], [2.0, 1.0]])]
        for m in bad:
            with self.assertRaisesRegex(sc.InvalidArgumentError, "metric"):
                sc.RobustCoverMpc(policy, tube_rate=rate, metric=m, **options)
        for m in bad[1:]:
            with self.assertRaisesRegex(sc.InvalidArgumentError, "metric"):
                sc.estimate_one_sided_lipschitz(field, region, samples=4, metric=m)

    def test_asynchronous_plans_match_synchronous(self):
        # A Python law planned on a background thread while the loop runs:
        # the same records as planning before boundary returns (the
        # synchronous controller is the oracle), and a law that raises in
        # the background raises at the next boundary, without a deadlock.
        world = self.world
        policy = sc.FeedbackPolicy(python_system(), lambda x: -K * nav_gradient(world, KAPPA, x), DELTA / 20)
        eps = sc.tube_radius(0.0, MU, L, DELTA)
        results = []
        for asynchronous in (False, True):
            mpc = sc.RobustCoverMpc(policy, delta=DELTA, eps=eps, lipschitz=L, cover="optimized", lattice="A2*",
                                    threads=2, asynchronous_plans=asynchronous)
            results.append(sc.run_closed_loop(mpc, sc.paper_perturbation(X0, 0.1), X0, horizons=3, world=world))
        sync, asyn = results
        self.assertEqual(len(sync.boundaries), 3)
        for s, a in zip(sync.boundaries, asyn.boundaries):
            self.assertFalse(s.asynchronous)
            self.assertTrue(a.asynchronous)
            self.assertEqual(s.chosen, a.chosen)
            np.testing.assert_array_equal(s.measured, a.measured)
            np.testing.assert_array_equal(s.predicted, a.predicted)
            np.testing.assert_array_equal(s.chosen_center, a.chosen_center)
            self.assertEqual(s.deviation, a.deviation)
            self.assertEqual(s.wait_seconds, 0.0)
            self.assertGreaterEqual(a.boundary_seconds, a.wait_seconds)
        np.testing.assert_array_equal(sync.final_state, asyn.final_state)

        calls = []
        main = threading.get_ident()

        class LawError(RuntimeError):
            pass

        def law(x):
            # Only the plans off the calling thread fail, after a while:
            # Control on the calling thread never raises.
            if threading.get_ident() != main:
                calls.append(1)
                if len(calls) > 400:
                    raise LawError("law failed in the background")
            return -K * nav_gradient(world, KAPPA, x)

        mpc = sc.RobustCoverMpc(sc.FeedbackPolicy(python_system(), law, DELTA / 20), delta=DELTA, eps=eps,
                                lipschitz=L, cover="optimized", lattice="A2*", threads=2, asynchronous_plans=True)
        with self.assertRaises(LawError):
            sc.run_closed_loop(mpc, sc.paper_perturbation(X0, 0.1), X0, horizons=20)
        # Then, until reset, a RuntimeError that names it.
        with self.assertRaisesRegex(RuntimeError, "law failed in the background"):
            mpc.wait_for_plans()
        del mpc  # joins its background thread without the GIL


if __name__ == "__main__":
    unittest.main()
