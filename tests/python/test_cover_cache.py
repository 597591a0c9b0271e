# Copyright 2026 The spherecover Authors.
"""CoverCache.store and CoverCache.load: covers computed once, reused by
later runs (docs/python.md, "Covers that persist")."""
import json
import os
import pathlib
import tempfile
import unittest

import numpy as np

import spherecover as sc

MU, L, DELTA = 0.1, 3.0, 0.1
X0 = np.array([0.4, 0.6])


def run(cache, cover, horizons=4):
    """The paper's loop (Sec. V) with the C++ system and law, covers from cache."""
    world = sc.SphereWorld.paper_example()
    policy = sc.FeedbackPolicy(sc.single_integrator(2, MU), sc.navigation_feedback_law(world, 2.3, 0.01),
                               DELTA / 20)
    eps = sc.tube_radius(0.0, MU, L, DELTA)
    mpc = sc.RobustCoverMpc(policy, delta=DELTA, eps=eps, lipschitz=L, cover=cover, lattice="A2*", threads=2,
                            cover_cache=cache)
    return sc.run_closed_loop(mpc, sc.paper_perturbation(X0, 0.1), X0, horizons=horizons, world=world)


class CoverCacheStoreTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = pathlib.Path(self.tmp.name) / "covers"

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_loaded_cache_gives_the_same_run_without_computing(self):
        for cover in ("optimized", "best"):
            with self.subTest(cover=cover):
                first = sc.CoverCache()
                ref = run(first, cover)
                self.assertGreaterEqual(first.computed, 1)
                d = self.dir / cover
                self.assertEqual(first.store(d), len(first))  # a pathlib.Path
                loaded = sc.CoverCache.load(str(d))  # or a str
                self.assertEqual(len(loaded), len(first))
                res = run(loaded, cover)
                self.assertEqual(loaded.computed, 0, "a stored cover was computed again")
                for a, b in zip(ref.boundaries, res.boundaries):
                    self.assertEqual(a.n_centers, b.n_centers)
                    self.assertEqual(a.cover_method, b.cover_method)
                    self.assertEqual(a.chosen, b.chosen)
                    self.assertEqual(a.decoded, b.decoded)  # the lattice frame is stored too
                    np.testing.assert_array_equal(a.chosen_center, b.chosen_center)
                np.testing.assert_array_equal(ref.final_state, res.final_state)
                for h_ref, h in zip(ref.horizons, res.horizons):
                    np.testing.assert_array_equal(h_ref.cover_centers, h.cover_centers)

    def test_every_stored_file_is_a_cover_file(self):
        cache = sc.CoverCache()
        cache.get(2, 2.5, "centered")
        cache.get(3, 2.0, "optimized")
        cache.store(self.dir)
        index = json.loads((self.dir / "cover_cache.json").read_text())
        self.assertEqual(index["format"], "spherecover-cover-cache/1")
        for entry in index["covers"]:
            c = sc.read_cover(str(self.dir / entry["file"]))
            self.assertEqual(c.dim, entry["dim"])
            self.assertTrue(c.certificate.covered)

    def test_overwrite_needs_the_flag(self):
        cache = sc.CoverCache()
        cache.get(2, 2.5, "centered")
        cache.store(self.dir)
        before = (self.dir / "cover_cache.json").read_text()
        other = sc.CoverCache()
        other.get(2, 3.0, "centered")
        other.get(2, 3.5, "centered")
        with self.assertRaises(sc.DataFileError) as e:
            other.store(self.dir)
        self.assertEqual(e.exception.file, str(self.dir / "cover_cache.json"))
        self.assertIn("overwrite", str(e.exception))
        self.assertEqual((self.dir / "cover_cache.json").read_text(), before)
        self.assertFalse((self.dir / "cover-001.json").exists(), "a refused store wrote a file")
        self.assertEqual(other.store(self.dir, overwrite=True), 2)
        self.assertEqual(len(sc.CoverCache.load(self.dir)), 2)

    def test_a_corrupted_file_is_refused_by_name(self):
        cache = sc.CoverCache()
        cache.get(2, 2.5, "centered")
        cache.store(self.dir)
        f = self.dir / "cover-000.json"
        text = f.read_text()
        f.write_text(text[: len(text) // 2])
        with self.assertRaises(sc.DataFileError) as e:
            sc.CoverCache.load(self.dir)
        self.assertEqual(e.exception.file, str(f))
        self.assertIn("cover-000.json", str(e.exception))
        # Valid JSON, but not the key's cover: another ratio.
        j = json.loads(text)
        j["radius"] = 2.0
        f.write_text(json.dumps(j))
        with self.assertRaises(sc.DataFileError) as e:
            sc.CoverCache.load(self.dir)
        self.assertEqual((e.exception.file, e.exception.field), (str(f), "radius"))
        f.write_text(text)
        self.assertEqual(len(sc.CoverCache.load(self.dir)), 1)
        # add_from merges into a cache and keeps what it holds.
        self.assertEqual(cache.add_from(self.dir), 0)

    def test_path_argument(self):
        with self.assertRaises(sc.InvalidArgumentError):
            sc.CoverCache().store(3)
        with self.assertRaises(sc.DataFileError) as e:
            sc.CoverCache.load(self.dir)  # nothing there
        self.assertEqual(e.exception.file, os.path.join(str(self.dir), "cover_cache.json"))


if __name__ == "__main__":
    unittest.main()
