# Copyright 2026 The spherecover Authors.
"""The tubes of Theorem 1 and (8) against a direct numpy evaluation."""
import unittest

import numpy as np

import spherecover as sc


def theorem1(eps, mu, L, t):
    """R(t) = eps e^{Lt} + mu (e^{Lt} - 1) / L, written out (paper Theorem 1)."""
    return eps * np.exp(L * t) + mu * (np.exp(L * t) - 1.0) / L


class TubeTest(unittest.TestCase):
    def test_against_numpy(self):
        t = np.linspace(0.0, 2.0, 41)
        for eps, mu, L in [(0.011662, 0.1, 3.0), (0.5, 0.0, 0.7), (0.0, 2.0, 10.0)]:
            np.testing.assert_allclose(sc.tube_radius(eps, mu, L, t), theorem1(eps, mu, L, t), rtol=1e-13, atol=1e-16)

    def test_vectorised_broadcast(self):
        L = np.array([[0.5], [1.0], [3.0]])
        t = np.array([0.1, 0.2])
        out = sc.tube_radius(0.01, 0.1, L, t)
        self.assertEqual(out.shape, (3, 2))
        np.testing.assert_allclose(out, theorem1(0.01, 0.1, L, t), rtol=1e-13)

    def test_zero_lipschitz_limit(self):
        self.assertAlmostEqual(sc.tube_radius(0.2, 0.1, 0.0, 3.0), 0.2 + 0.1 * 3.0, places=15)
        self.assertAlmostEqual(sc.tube_radius(0.2, 0.1, 1e-12, 3.0), 0.5, places=10)

    def test_paper_numbers(self):
        # Sec. V: mu = 0.1, L = 3, delta = 0.1: R1 = 0.0117, R2 = 0.0275.
        r1 = sc.tube_radius(0.0, 0.1, 3.0, 0.1)
        self.assertAlmostEqual(r1, 0.0117, delta=5e-5)
        r2 = sc.steady_state_bound(r1, 0.1, 3.0, 0.1)
        self.assertAlmostEqual(r2, 0.027404, delta=1e-6)
        self.assertAlmostEqual(r2, theorem1(r1, 0.1, 3.0, 0.1), places=15)

    def test_uncovered_grows(self):
        r = [sc.uncovered_radius(0.01, 0.1, 3.0, 0.1, k) for k in range(5)]
        np.testing.assert_allclose(r, theorem1(0.01, 0.1, 3.0, 0.1 * np.arange(5)), rtol=1e-13)
        self.assertTrue(all(b > a for a, b in zip(r, r[1:])))

    def test_feasibility_in_a_metric(self):
        # A straight plan in the empty unit disk: with P = 9 I the tube in
        # |.|_P is the Euclidean one at eps / 3 and mu / 3, and its margin
        # is 1 - |end| - R(delta) / 3 exactly (the speed bound makes the
        # between-knot deviation 0).
        world = sc.SphereWorld([0.0, 0.0], 1.0, [])
        times = np.linspace(0.0, 0.2, 11)
        states = np.array([[-0.5, -0.2 - t] for t in times])
        plan = sc.NominalPlan(states[0], 0.2, times, states, np.zeros((11, 2)))
        f = sc.check_tube_feasibility(plan, 0.2, 0.01, 0.1, 3.0, world, speed_bound=1.0,
                                      tube_rate=3.0, metric=9.0 * np.eye(2))
        self.assertAlmostEqual(f.margin, 1.0 - np.hypot(0.5, 0.4) - theorem1(0.01, 0.1, 3.0, 0.2) / 3,
                               places=9)
        with self.assertRaisesRegex(ValueError, "tube_rate"):
            sc.check_tube_feasibility(plan, 0.2, 0.01, 0.1, 3.0, world, metric=np.eye(2))

    def test_negative_rate(self):
        # A one-sided rate l < 0 (a contracting loop): the closed form of
        # e' = l e + mu, e(0) = eps, and its limit mu / |l|.
        t = np.linspace(0.0, 3.0, 31)
        for eps, mu, l in [(0.02, 0.1, -0.5), (0.2, 0.1, -3.0), (0.0, 0.3, -50.0)]:
            np.testing.assert_allclose(sc.tube_radius(eps, mu, l, t), theorem1(eps, mu, l, t), rtol=1e-13, atol=1e-16)
        self.assertAlmostEqual(sc.tube_radius(0.5, 0.1, -2.0, 40.0), 0.05, places=15)
        # Continuous at 0 from below: R(-a) = R(0) - (eps t + mu t^2 / 2) a + O(a^2).
        for a in [1e-6, 1e-9, 1e-12]:
            self.assertAlmostEqual(sc.tube_radius(0.2, 0.1, -a, 3.0), 0.5 - (0.6 + 0.45) * a, delta=10 * a * a + 1e-16)
        with self.assertRaisesRegex(sc.InvalidArgumentError, "L = nan"):
            sc.tube_radius(0.1, 0.1, float("nan"), 1.0)

    def test_one_sided_estimate_and_controller_rate(self):
        world = sc.SphereWorld.paper_example()
        a = np.array([[-1.0, 4.0], [0.0, -2.0]])
        l = sc.estimate_one_sided_lipschitz(lambda x: a @ x, world, 0.02, samples=50)
        mu2 = np.linalg.eigvalsh(0.5 * (a + a.T)).max()
        self.assertAlmostEqual(l.value, mu2, delta=1e-6)
        self.assertEqual(l.kind, "estimated")
        self.assertIn("clearance >= 0.02", l.region)
        self.assertEqual(sc.OneSidedLipschitzConstant.given(-1.5).value, -1.5)
        neg = sc.estimate_one_sided_lipschitz(lambda x: -2.0 * x, world, 0.02, samples=50)
        self.assertAlmostEqual(neg.value, -2.0, delta=1e-6)

        system = sc.single_integrator(2, 0.05)
        policy = sc.FeedbackPolicy(system, lambda x: -2.0 * x, step=0.01)
        default = sc.RobustCoverMpc(policy, delta=0.2, eps=0.05, lipschitz=2.0)
        self.assertEqual(default.tube_rate, 2.0)
        self.assertAlmostEqual(default.steady_bound, sc.steady_state_bound(0.05, 0.05, 2.0, 0.2), places=15)
        one_sided = sc.RobustCoverMpc(policy, delta=0.2, eps=0.05, lipschitz=2.0, tube_rate=-2.0)
        self.assertEqual(one_sided.tube_rate, -2.0)
        self.assertAlmostEqual(one_sided.steady_bound, sc.steady_state_bound(0.05, 0.05, -2.0, 0.2), places=15)
        self.assertLess(one_sided.steady_bound, 0.05)
        with self.assertRaisesRegex(sc.InvalidArgumentError, "tube_rate = nan"):
            sc.RobustCoverMpc(policy, delta=0.2, eps=0.05, lipschitz=2.0, tube_rate=float("nan"))


class RegionTest(unittest.TestCase):
    def test_regions_estimates_and_exits(self):
        # F(x) = x^2 / 2 (componentwise): J = diag(x), |J|_2 = max |x_i|.
        box = sc.Region.box([-1.0, -3.0], [2.0, 1.0])
        self.assertEqual(box.kind, "box")
        pts = box.sample(500, seed=3)
        self.assertEqual(pts.shape, (500, 2))
        self.assertTrue(all(box.contains(p) for p in pts))
        self.assertAlmostEqual(box.excess([3.0, 0.0]), 1.0, places=15)
        np.testing.assert_array_equal(box.project([3.0, 5.0]), [2.0, 1.0])
        est = sc.estimate_lipschitz(lambda x: 0.5 * x * x, box, samples=200)
        self.assertLessEqual(est.value, 3.0 + 1e-9)
        self.assertGreater(est.value, 3.0 - 1e-3)
        self.assertEqual(est.domain.describe(), box.describe())
        self.assertEqual(est.region, box.describe())
        # Rows of the tube's points are points.
        tube = sc.Region.tube(np.array([[0.0, 0.0], [2.0, 0.0]]), 0.25)
        self.assertTrue(tube.contains([1.0, 0.2]))
        self.assertFalse(tube.contains([1.0, 0.3]))
        l = sc.estimate_one_sided_lipschitz(lambda x: -x - x ** 3, sc.Region.ball([0.0, 0.0], 1.0), samples=200)
        self.assertLessEqual(l.value, -1.0 + 1e-9)
        self.assertGreater(l.value, -1.0 - 1e-3)
        with self.assertRaisesRegex(sc.InvalidArgumentError, "radius = 0"):
            sc.Region.ball([0.0, 0.0], 0.0)

        # A controller whose rate region is a ball around the start: the run
        # leaves it, and every boundary's flag agrees with the trajectory.
        system = sc.single_integrator(2, 0.05)
        policy = sc.FeedbackPolicy(system, lambda x: -2.0 * x, step=0.01)
        x0 = np.array([1.0, -0.5])
        mpc = sc.RobustCoverMpc(policy, delta=0.2, eps=0.05, lipschitz=2.0, cover="optimized",
                                rate_region=sc.Region.ball(x0, 0.3))
        g = sc.random_admissible_perturbation(2, 0.05, 1.0, 3)
        result = sc.run_closed_loop(mpc, g, x0, horizons=6)
        self.assertGreater(result.region_state_exits, 0)
        self.assertGreater(result.region_mouth_exits, 0)
        self.assertEqual(result.rate_region, "ball B((1, -0.5), 0.3)")
        for b in result.boundaries:
            self.assertEqual(b.outside_region, np.linalg.norm(b.measured - x0) > 0.3)
        self.assertEqual(result.region_exits[0].what, "mouth")
        self.assertEqual(len(mpc.region_exits), len(result.region_exits))


if __name__ == "__main__":
    unittest.main()
