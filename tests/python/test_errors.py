# Copyright 2026 The spherecover Authors.
"""The library's exceptions as Python exceptions, and bad numpy input."""
import os
import tempfile
import unittest

import numpy as np

import spherecover as sc


class ErrorTest(unittest.TestCase):
    def test_types(self):
        self.assertTrue(issubclass(sc.InvalidArgumentError, ValueError))
        self.assertTrue(issubclass(sc.DataFileError, OSError))
        self.assertTrue(issubclass(sc.DataFileError, ValueError))

    def test_eps_not_positive(self):
        for eps in (0.0, -1.0, float("nan"), float("inf")):
            with self.assertRaises(ValueError) as cm:
                sc.lattice_cover(radius=1.0, eps=eps, dim=2)
            self.assertIsInstance(cm.exception, sc.InvalidArgumentError)
            self.assertIn("eps", str(cm.exception))

    def test_nan_inputs(self):
        with self.assertRaisesRegex(ValueError, r"center\[1\] = nan"):
            sc.lattice_cover(radius=1.0, eps=0.5, center=[0.0, float("nan")])
        dec = sc.decoder("A2*")
        with self.assertRaisesRegex(ValueError, r"points\[1, 0\] = inf"):
            dec.closest(np.array([[0.0, 0.0], [np.inf, 0.0]]))
        with self.assertRaisesRegex(ValueError, "2\\^46"):
            dec.closest([1e15, 0.0])
        with self.assertRaises(ValueError):
            sc.tube_radius(0.1, float("nan"), 3.0, 0.1)
        with self.assertRaisesRegex(ValueError, "mu"):
            sc.steady_state_bound(0.1, -1.0, 3.0, 0.1)

    def test_wrong_shapes_and_types(self):
        dec = sc.decoder("A2*")
        with self.assertRaisesRegex(ValueError, r"expected shape \(m, 2\) or \(2,\), got \(3, 3\)"):
            dec.closest(np.zeros((3, 3)))
        with self.assertRaisesRegex(ValueError, "got \\(3,\\)"):
            dec.closest([1.0, 2.0, 3.0])
        with self.assertRaisesRegex(ValueError, "points"):
            dec.closest("abc")
        with self.assertRaisesRegex(ValueError, "dtype"):
            dec.closest(np.array([1 + 2j, 0j]))
        ball = sc.Ball([0.0, 0.0], 1.0)
        with self.assertRaisesRegex(ValueError, "centers"):
            sc.BallCover(ball, 0.5, np.zeros((4, 3)))
        with self.assertRaisesRegex(ValueError, "radius"):
            sc.Ball([0.0, 0.0], -1.0)

    def test_unknown_lattice(self):
        with self.assertRaises(sc.InvalidArgumentError) as cm:
            sc.lattice("A2**")
        self.assertIn("A2**", str(cm.exception))
        with self.assertRaises(ValueError):
            sc.best_covering(0)

    def test_data_file_error(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.json")
            with open(path, "w") as f:
                f.write('{"format": "spherecover-cover/1", "dim": 2, "ball_center": [0, 0], '
                        '"radius": 1, "eps": -1, "centers": [[0, 0]]}')
            with self.assertRaises(sc.DataFileError) as cm:
                sc.read_cover(path)
            self.assertEqual(cm.exception.field, "eps")
            self.assertIn("bad.json", cm.exception.file)
            self.assertIn("eps", str(cm.exception))
            with self.assertRaises(OSError):
                sc.read_cover(os.path.join(d, "missing.json"))

    def test_python_callback_errors(self):
        def bad_shape(x, u):
            return np.zeros(3)

        system = sc.System("bad", 2, 2, bad_shape, mu=0.1)
        with self.assertRaisesRegex(ValueError, "returned value"):
            system.evaluate([0.0, 0.0], [0.0, 0.0])

        class Boom(RuntimeError):
            pass

        def raises(x, u):
            raise Boom("from f")

        policy = sc.FeedbackPolicy(sc.System("boom", 2, 2, raises, mu=0.1), lambda x: -x, 0.01)
        with self.assertRaises(Boom):
            policy.plan([0.1, 0.2], 0.1)


if __name__ == "__main__":
    unittest.main()
