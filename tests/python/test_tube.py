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


if __name__ == "__main__":
    unittest.main()
