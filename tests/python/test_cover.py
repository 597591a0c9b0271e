# Copyright 2026 The spherecover Authors.
"""Covers, certificates, refinement and cover files from Python (issue 5).

The paper's example (Sec. V): eps = R1 = 0.011662 and R2 = 0.027404; the
centred hexagonal cover of B(0, R2) has N = 13 (the paper's Fig. 4). Every
cover is also checked here by an independent numpy sampler.
"""
import math
import os
import tempfile
import unittest

import numpy as np

import spherecover as sc

EPS = 0.011662
R2 = 0.027404


def sampled_gap(cover, samples=20000, seed=3):
    """Largest sampled distance from a point of the ball to its nearest centre."""
    rng = np.random.default_rng(seed)
    n = cover.dim
    d = rng.normal(size=(samples, n))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    r = cover.ball.radius * rng.random(samples) ** (1.0 / n)
    x = cover.ball.center + d * r[:, None]
    # The sphere itself, where the gaps are largest.
    x = np.vstack([x, cover.ball.center + d * cover.ball.radius])
    c = cover.centers
    dist = np.sqrt(((x[:, None, :] - c[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
    return dist.max()


class LatticeCoverTest(unittest.TestCase):
    def test_paper_centred_cover(self):
        cover = sc.lattice_cover(radius=R2, eps=EPS, dim=2, lattice="A2*", placement="centered")
        self.assertEqual(cover.count, 13)
        self.assertEqual(cover.centers.shape, (13, 2))
        self.assertTrue(cover.centers.flags["C_CONTIGUOUS"])
        self.assertEqual(cover.certificate.kind, "lattice")
        self.assertTrue(cover.certificate.covered)
        self.assertTrue(cover.is_lattice_cover)
        self.assertEqual(cover.method, "lattice:A2*:centered")
        # A lattice point at the centre (Fig. 2).
        self.assertAlmostEqual(np.linalg.norm(cover.centers, axis=1).min(), 0.0, places=15)
        self.assertLessEqual(sampled_gap(cover), EPS * (1 + 1e-9))
        count, exact, _, se = sc.count_lattice_cover(radius=R2, eps=EPS, dim=2, lattice="A2*")
        self.assertEqual((count, exact, se), (13, True, 0.0))
        # Beyond max_points: the sampled estimate and its standard error.
        count, exact, method, se = sc.count_lattice_cover(radius=2.0, eps=1.0, dim=8, lattice="SC8", max_points=100)
        self.assertFalse(exact)
        self.assertIn("random descents", method)
        self.assertGreater(se, 0.0)
        self.assertLess(abs(count - 21657), 4 * se)  # the exact count (lattice_cover_test.cc)
        with self.assertRaises(ValueError):
            sc.count_lattice_cover(radius=2.0, eps=1.0, dim=8, lattice="SC8", estimate_paths=-1)

    def test_optimized_has_fewer_and_verifies(self):
        cover = sc.lattice_cover(radius=R2, eps=EPS, dim=2, lattice="hexagonal", placement="optimized", seed=1)
        self.assertLess(cover.count, 13)
        cert = sc.verify_cover(cover)
        self.assertEqual(cert.kind, "exact")
        self.assertTrue(cert.covered)
        self.assertLessEqual(cert.max_gap, EPS * (1 + 1e-12))
        self.assertLessEqual(sampled_gap(cover), cert.max_gap + 1e-12)

    def test_anchored_covers_share_one_lattice(self):
        # Two mouths, one fixed hexagonal lattice through the anchor: every
        # centre minus the anchor is an integer combination of the scaled
        # basis (checked here with numpy, not the library's frame).
        anchor = np.array([0.004, -0.011])
        lat = sc.lattice("A2*")
        scale = EPS / lat.covering_radius
        basis = scale * np.asarray(lat.basis)
        for c in ([0.3, -0.2], [0.31, -0.2]):
            cover = sc.lattice_cover(radius=R2, eps=EPS, center=c, lattice="A2*", placement="anchored", anchor=anchor)
            self.assertEqual(cover.method, "lattice:A2*:anchored")
            k = np.linalg.solve(basis, (cover.centers - anchor).T)
            self.assertLess(np.abs(k - np.round(k)).max(), 1e-9)
            self.assertLessEqual(sampled_gap(cover), EPS * (1 + 1e-9))
        with self.assertRaises(sc.InvalidArgumentError):
            sc.lattice_cover(radius=R2, eps=EPS, dim=2, placement="centered", anchor=anchor)
        with self.assertRaises(sc.InvalidArgumentError):
            sc.lattice_cover(radius=R2, eps=EPS, dim=2, placement="anchored", anchor=[0.0, math.nan])

    def test_removing_a_centre_uncovers(self):
        cover = sc.lattice_cover(radius=R2, eps=EPS, dim=2, lattice="A2*")
        ball = sc.Ball([0.0, 0.0], R2)
        partial = sc.BallCover(ball, EPS, cover.centers[1:])
        cert = sc.certify_exact(partial)
        self.assertFalse(cert.covered)
        self.assertGreater(cert.max_gap, EPS)
        # The witness is a point of the ball at that gap from every centre.
        w = cert.witness
        self.assertLessEqual(np.linalg.norm(w), R2 * (1 + 1e-12))
        self.assertAlmostEqual(np.linalg.norm(partial.centers - w, axis=1).min(), cert.max_gap, places=12)

    @unittest.skipIf(os.environ.get("SPHERECOVER_INSTRUMENTED"),
                     "11 s under the sanitizers; the empirical certificate runs instrumented in the C++ tests")
    def test_higher_dimension_empirical(self):
        cover = sc.lattice_cover(radius=1.0, eps=0.5, dim=4, center=[1.0, 2.0, 3.0, 4.0])
        self.assertTrue(cover.certificate.covered)
        cert = sc.verify_cover(cover, samples=4000, ascent_starts=20)
        self.assertEqual(cert.kind, "empirical")
        self.assertTrue(cert.covered)
        self.assertEqual(cert.samples, 4000)
        self.assertLessEqual(sampled_gap(cover, samples=4000), 0.5 * (1 + 1e-9))

    def test_nearest_center_index(self):
        cover = sc.lattice_cover(radius=R2, eps=EPS, dim=2, lattice="A2*")
        index = sc.NearestCenterIndex(cover)
        self.assertTrue(index.uses_decoder)
        rng = np.random.default_rng(2)
        x = rng.uniform(-R2 / 1.5, R2 / 1.5, size=(100, 2))
        idx, dist = index.nearest(x)
        d = np.linalg.norm(x[:, None, :] - cover.centers[None, :, :], axis=2)
        np.testing.assert_allclose(dist, d.min(axis=1), atol=1e-15)
        np.testing.assert_allclose(d[np.arange(100), idx], d.min(axis=1), atol=1e-15)


class ShellAndFewestTest(unittest.TestCase):
    def test_design_bound_shell_says_its_witness_is_not_at_the_gap(self):
        # K12's 756 minimal vectors: the angle is the design bound of a
        # 5-design, so the witness is only the deepest point known.
        cover = sc.shell_cover(radius=1.1, eps=1.0, dim=12)
        self.assertEqual(cover.method, "shell:K12-min")
        self.assertEqual(len(cover.centers), 756)
        self.assertFalse(cover.certificate.witness_attains_gap)
        self.assertIn("the deepest point known", cover.certificate.brief_report(1.0))
        octahedron = sc.shell_cover(radius=1.2, eps=1.0, dim=3)
        self.assertTrue(octahedron.certificate.witness_attains_gap)

    def test_octahedron_shell(self):
        # Six balls on the octahedron cover R/eps up to 1/sqrt(2/3) = 1.2247.
        cover = sc.shell_cover(radius=1.2, eps=1.0, dim=3)
        self.assertEqual(cover.count, 6)
        self.assertEqual(cover.certificate.kind, "shell")
        self.assertTrue(cover.certificate.covered)
        exact = sc.certify_exact(cover)
        self.assertAlmostEqual(exact.max_gap, cover.certificate.max_gap, places=9)
        self.assertLessEqual(sampled_gap(cover), 1.0)
        with self.assertRaises(sc.InvalidArgumentError):
            sc.shell_cover(radius=3.0, eps=1.0, dim=3)

    def test_fewest_matches_the_command(self):
        # 6-D at R/eps = 1.02: the cross-polytope's 12 balls (103 for the best
        # lattice clip, docs/covers.md).
        candidates = sc.fewest_cover(radius=1.02, eps=1.0, dim=6, count_only=True)
        self.assertEqual(candidates[0][:2], ("shell:cross-polytope", 12))
        counts = [c[1] for c in candidates]
        self.assertEqual(counts, sorted(counts))
        cover, ranking = sc.fewest_cover(radius=1.158, eps=1.0, dim=3, starts=8, hops=0)
        self.assertEqual(cover.count, ranking[0][1])
        self.assertLessEqual(sampled_gap(cover), 1.0 + 1e-12)


class RefineTest(unittest.TestCase):
    def test_three_disks(self):
        # Three equal disks cover the unit disk at r = sqrt(3)/2 (classical).
        s = sc.minimal_covering_radius(2, 3, starts=8, seed=1)
        self.assertAlmostEqual(s.radius, math.sqrt(3) / 2, places=5)
        self.assertEqual(s.cover.certificate.kind, "exact")
        self.assertEqual(s.cover.count, 3)

    def test_fewer_balls_paper(self):
        s = sc.fewer_balls(radius=R2, eps=EPS, dim=2, lattice="A2*", starts=20, seed=1)
        self.assertLess(s.cover.count, 12)
        self.assertTrue(s.cover.certificate.covered)
        self.assertLessEqual(s.radius, EPS)
        self.assertLessEqual(sampled_gap(s.cover), EPS * (1 + 1e-9))

    @unittest.skipIf(os.environ.get("SPHERECOVER_INSTRUMENTED"),
                     "the 4-D refinement is some 40 times slower under the sanitizers; "
                     "test_fewer_balls_from_refuses_an_uncertified_start runs the binding instrumented")
    def test_fewer_balls_from_the_cross_polytope_in_4d(self):
        # The start of fewest_cover in 4-D: the cross-polytope's 8 balls at
        # R/eps = 1.05, two of which can go with seed 3 (docs/covers.md).
        start = sc.shell_cover(radius=1.05, eps=1.0, dim=4)
        self.assertEqual(start.count, 8)
        s = sc.fewer_balls_from(start, starts=1, max_iterations=60, seed=3)
        self.assertEqual(s.cover.count, 6)
        self.assertEqual(s.cover.certificate.kind, "exact")
        self.assertTrue(s.cover.certificate.covered)
        self.assertLessEqual(sampled_gap(s.cover), 1.0 + 1e-9)

    def test_fewer_balls_from_refuses_an_uncertified_start(self):
        start = sc.shell_cover(radius=1.05, eps=1.0, dim=4)
        # The same centres at eps = 0.9, below their gap of about 0.91.
        short = sc.BallCover(start.ball, 0.9, start.centers)
        with self.assertRaisesRegex(sc.InvalidArgumentError, "not certified"):
            sc.fewer_balls_from(short)

    @unittest.skipIf(os.environ.get("SPHERECOVER_INSTRUMENTED"),
                     "13 s under the sanitizers; test_fewer_balls_paper runs the same binding instrumented")
    def test_fewer_balls_ellipsoid(self):
        # An ellipsoidal mouth: gaps in |.|_P, checked here by numpy sampling
        # of the ellipsoid x = c + L'^-1 y, |y| <= R (P = L L').
        P = np.array([[4.0, 1.0], [1.0, 2.0]])
        c = np.array([0.4, -0.3])
        s = sc.fewer_balls(radius=R2, eps=EPS, center=c, lattice="A2*", starts=20, seed=1, P=P)
        self.assertLess(s.cover.count, 12)
        self.assertTrue(s.cover.certificate.covered)
        self.assertEqual(s.cover.certificate.kind, "exact")
        L = np.linalg.cholesky(P)
        rng = np.random.default_rng(4)
        th = rng.uniform(0, 2 * math.pi, 20000)
        r = np.sqrt(rng.random(20000))
        r[::4] = 1.0
        y = R2 * r[:, None] * np.stack([np.cos(th), np.sin(th)], axis=1)
        x = c + np.linalg.solve(L.T, y.T).T
        d = x[:, None, :] - s.cover.centers[None, :, :]
        gaps = np.sqrt(np.einsum("ijk,kl,ijl->ij", d, P, d)).min(axis=1)
        self.assertLessEqual(gaps.max(), EPS * (1 + 1e-9))


class CoverFileTest(unittest.TestCase):
    def test_round_trip(self):
        cover = sc.lattice_cover(radius=R2, eps=EPS, dim=2, lattice="A2*", placement="optimized")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "c.json")
            sc.write_cover(path, cover, command="test_cover.py", seed=1)
            back = sc.read_cover(path)
        np.testing.assert_array_equal(back.centers, cover.centers)
        self.assertEqual(back.eps, cover.eps)
        self.assertEqual(back.certificate.kind, "lattice")
        self.assertEqual(sc.cover_from_json(cover.to_json()).count, cover.count)


if __name__ == "__main__":
    unittest.main()
