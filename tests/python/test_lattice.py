# Copyright 2026 The spherecover Authors.
"""Lattices, the catalog and the decoders from Python (issue 5).

Known values are independent oracles from the literature, not from the
library: Conway & Sloane, "Sphere Packings, Lattices and Groups" (SPLAG),
3rd ed., Table 2.1 (covering thickness Theta) and ch. 4 (covering radii).
"""
import itertools
import math
import unittest

import numpy as np

import spherecover as sc


def brute_force_closest(basis, x, centre, radius=2):
    """Nearest lattice point among coefficients centre + [-radius, radius]^n."""
    n = basis.shape[0]
    offsets = np.array(list(itertools.product(range(-radius, radius + 1), repeat=n)), dtype=float)
    pts = (offsets + centre) @ basis.T
    d = np.linalg.norm(pts - x, axis=1)
    return pts[np.argmin(d)], d.min()


class CatalogTest(unittest.TestCase):
    def test_names_and_aliases(self):
        names = sc.catalog()
        for name in ("Z2", "A2*", "A3*", "D4", "E8", "Leech"):
            self.assertIn(name, names)
        self.assertEqual(sc.lattice("hexagonal").name, "A2*")
        self.assertEqual(sc.lattice("bcc").name, "A3*")
        self.assertTrue(all(sc.lattice(n).dim == 2 for n in sc.catalog(dim=2)))
        self.assertEqual(sc.lattice("best", dim=2).name, sc.best_covering(2).name)

    def test_known_thickness_splag_table_2_1(self):
        # SPLAG Table 2.1: A2* 1.2092 (= 2 pi / (3 sqrt 3)), A3* 1.4635,
        # E8 4.0587 (= pi^4 / 24: rho = 1 at det 1).
        expected = {"A2*": 2 * math.pi / (3 * math.sqrt(3)), "A3*": 1.4635, "E8": math.pi ** 4 / 24}
        for name, theta in expected.items():
            lat = sc.lattice(name)
            self.assertAlmostEqual(lat.thickness, theta, delta=1e-4, msg=name)
            v_n = math.pi ** (lat.dim / 2) / math.gamma(lat.dim / 2 + 1)
            self.assertAlmostEqual(lat.normalized_thickness, theta / v_n, delta=1e-4, msg=name)
        # Z^n: rho = sqrt(n)/2 at det 1 (the deep hole (1/2, ..., 1/2)).
        z3 = sc.lattice("Z3")
        self.assertAlmostEqual(z3.covering_radius, math.sqrt(3) / 2, places=12)
        # E8 at minimal norm 2: covering radius 1 (SPLAG ch. 4 sec. 8.1).
        e8 = sc.lattice("E8")
        self.assertAlmostEqual(e8.min_norm, 2.0, places=12)
        self.assertAlmostEqual(e8.covering_radius, 1.0, places=9)
        self.assertAlmostEqual(e8.det, 1.0, places=9)
        cert = e8.covering_radius_certificate
        self.assertIn(cert["certificate"], ("computed", "literature"))
        self.assertAlmostEqual(np.linalg.norm(cert["deep_hole"]), 1.0, places=9)

    def test_best_covering_records(self):
        self.assertEqual(sc.best_covering(2).name, "A2*")
        self.assertEqual(sc.best_covering(3).name, "A3*")
        rec = sc.best_known_covering_record(2)
        self.assertAlmostEqual(rec["thickness"], 1.2092, places=4)

    def test_gram_basis_consistent(self):
        lat = sc.lattice("D4")
        b = lat.basis
        np.testing.assert_allclose(b.T @ b, lat.gram, atol=1e-12)
        self.assertAlmostEqual(np.linalg.det(lat.gram), lat.det, places=9)
        self.assertIsNotNone(lat.exact_gram)

    def test_user_lattice_from_gram(self):
        # A2 with minimal norm 2: rho^2 = 2/3, and A2 is similar to A2*, so
        # the same thickness 1.2092 (SPLAG Table 2.1).
        lat = sc.Lattice([[2.0, -1.0], [-1.0, 2.0]], name="myA2")
        self.assertEqual(lat.name, "myA2")
        self.assertAlmostEqual(lat.min_norm, 2.0, places=12)
        self.assertAlmostEqual(lat.covering_radius ** 2, 2.0 / 3.0, places=9)
        self.assertEqual(lat.covering_radius_certificate["certificate"], "computed")
        self.assertAlmostEqual(lat.thickness, 2 * math.pi / (3 * math.sqrt(3)), places=6)
        cover = sc.lattice_cover(radius=2.0, eps=1.0, dim=2, lattice=lat)
        self.assertTrue(cover.certificate.covered)

    def test_delaunay_certificate_matches_the_voronoi_cell(self):
        # Two exact methods, and the closed form for A3*: rho^2 / min =
        # (n + 2) / 12 = 5/12 (SPLAG ch. 4 sec. 6.6).
        lat = sc.lattice("A3*")
        d = sc.delaunay_certificate(lat, check_every_simplex=True)
        self.assertTrue(d["certified"], d["failure"])
        v = sc.voronoi_cell(lat)
        self.assertEqual(d["covering_radius_squared_exact"], v["covering_radius_squared_exact"])
        self.assertAlmostEqual(d["covering_radius_squared"] / lat.min_norm, 5.0 / 12.0, places=12)
        self.assertAlmostEqual(np.linalg.norm(d["deep_hole"]), d["covering_radius"], places=12)
        self.assertGreater(d["simplex_classes"], 0)

    def test_user_lattice_rejected(self):
        with self.assertRaises(ValueError):
            sc.Lattice([[1.0, 2.0], [2.0, 1.0]])  # not positive definite
        with self.assertRaises(ValueError):
            sc.Lattice([[1.0, 0.0], [0.5, 1.0]])  # not symmetric
        with self.assertRaises(ValueError):
            sc.Lattice([[1.0, float("nan")], [float("nan"), 1.0]])


class DecoderTest(unittest.TestCase):
    def test_batched_equals_per_point_and_brute_force(self):
        rng = np.random.default_rng(5)
        for name in ("A2*", "A3*", "D4", "Z3"):
            lat = sc.lattice(name)
            dec = sc.decoder(lat)
            x = rng.normal(scale=3.0, size=(50, lat.dim))
            batch = dec.closest(x)
            self.assertEqual(batch.shape, x.shape)
            for i in range(len(x)):
                np.testing.assert_array_equal(dec.closest(x[i]), batch[i])
            inv = np.linalg.inv(lat.basis)
            for i in range(8):
                centre = np.round(inv @ x[i])
                p, d = brute_force_closest(lat.basis, x[i], centre, radius=2)
                self.assertLessEqual(np.linalg.norm(batch[i] - x[i]), d + 1e-9, msg=f"{name} point {i}")
            # Every decoded point is within the covering radius.
            self.assertLessEqual(np.linalg.norm(batch - x, axis=1).max(), lat.covering_radius + 1e-9)

    def test_generic_decoder_agrees(self):
        rng = np.random.default_rng(7)
        for name in ("D4", "E8"):
            lat = sc.lattice(name)
            fast, generic = sc.decoder(lat), sc.generic_decoder(lat)
            self.assertEqual(generic.name, "generic")
            x = rng.normal(scale=2.0, size=(200, lat.dim))
            d_fast = np.linalg.norm(fast.closest(x) - x, axis=1)
            d_gen = np.linalg.norm(generic.closest(x) - x, axis=1)
            np.testing.assert_allclose(d_fast, d_gen, atol=1e-9)

    def test_coefficients(self):
        lat = sc.lattice("A2*")
        pts, coeffs = sc.decoder(lat).closest(np.array([[0.3, 0.7], [-1.2, 2.5]]), coefficients=True)
        self.assertEqual(coeffs.dtype, np.int64)
        np.testing.assert_allclose(coeffs @ lat.basis.T, pts, atol=1e-12)

    def test_family_decoder(self):
        dec = sc.family_decoder("Zn", 3)
        np.testing.assert_array_equal(dec.closest([0.4, 1.6, -2.2]), [0.0, 2.0, -2.0])


if __name__ == "__main__":
    unittest.main()
