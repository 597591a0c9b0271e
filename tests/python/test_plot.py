# Copyright 2026 The spherecover Authors.
"""spherecover.plot: covers and closed loops drawn with matplotlib (issue 27).

Everything is drawn into Agg figures (headless), and checked through the
artists: one disk per centre, limits that hold the ball, a refused 4-D cover.
"""
import os
import subprocess
import sys
import unittest

import numpy as np

import spherecover as sc

try:
    import matplotlib

    # Headless whatever the environment says: install_and_consume runs these
    # tests without MPLBACKEND.
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Ellipse
except ImportError:  # the package itself must import without it (test below)
    matplotlib = None

EPS = 0.011662
R2 = 0.027404


def by_gid(ax, gid):
    """The artists of ax with that gid (patches, collections and lines)."""
    return [a for a in ax.get_children() if a.get_gid() == gid]


def contains(limits, lower, upper):
    return limits[0] <= lower and upper <= limits[1]


@unittest.skipIf(matplotlib is None, "matplotlib is not installed")
class PlotCoverTest(unittest.TestCase):
    def tearDown(self):
        plt.close("all")

    def test_paper_cover_has_one_disk_per_centre(self):
        cover = sc.lattice_cover(radius=R2, eps=EPS, dim=2, lattice="A2*")
        fig, ax = plt.subplots()
        self.assertIs(sc.plot.plot_cover(cover, ax), ax)
        (ball,) = by_gid(ax, "ball")
        self.assertIsInstance(ball, Circle)
        self.assertEqual(ball.get_radius(), R2)
        np.testing.assert_array_equal(ball.center, [0.0, 0.0])
        (disks,) = by_gid(ax, "eps-disks")
        self.assertEqual(len(disks.get_paths()), cover.count)
        self.assertEqual(cover.count, 13)  # the paper's Fig. 4
        (centres,) = by_gid(ax, "centers")
        np.testing.assert_array_equal(np.column_stack(centres.get_data()), cover.centers)
        # The limits hold the ball and every disk.
        reach = np.abs(cover.centers).max(axis=0) + EPS
        self.assertTrue(contains(ax.get_xlim(), -max(R2, reach[0]), max(R2, reach[0])))
        self.assertTrue(contains(ax.get_ylim(), -max(R2, reach[1]), max(R2, reach[1])))
        self.assertEqual(ax.get_aspect(), 1.0)
        # Every labelled part has a legend entry, without a warning.
        import warnings
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            labels = [t.get_text() for t in ax.legend().get_texts()]
        self.assertEqual(len(labels), 3)
        self.assertIn("N = 13", labels[1])
        fig.canvas.draw()  # the artists render

    def test_new_figure_and_parts(self):
        cover = sc.lattice_cover(radius=1.0, eps=0.3, dim=2, center=[2.0, -1.0], lattice="A2*")
        ax = sc.plot.plot_cover(cover, disks=False, ball_kw={"edgecolor": "r"})
        self.assertEqual(by_gid(ax, "eps-disks"), [])
        (ball,) = by_gid(ax, "ball")
        np.testing.assert_allclose(ball.get_edgecolor()[:3], [1.0, 0.0, 0.0])
        self.assertTrue(contains(ax.get_xlim(), 1.0, 3.0))
        self.assertTrue(contains(ax.get_ylim(), -2.0, 0.0))
        # A second cover on the same axes widens the limits, never narrows them.
        sc.plot.plot_cover(sc.lattice_cover(radius=0.5, eps=0.2, dim=2, center=[-3.0, 0.0]), ax)
        self.assertTrue(contains(ax.get_xlim(), -3.5, 3.0))
        self.assertEqual(len(by_gid(ax, "ball")), 2)

    def test_ellipsoid_cover_draws_ellipses(self):
        P = np.array([[2.0, 0.5], [0.5, 1.0]])
        cover = sc.lattice_cover(radius=1.0, eps=0.3, dim=2, P=P)
        ax = sc.plot.plot_cover(cover)
        (ball,) = by_gid(ax, "ball")
        self.assertIsInstance(ball, Ellipse)
        # The ellipse's semi-axes are r / sqrt(eigenvalues of P).
        w = np.linalg.eigvalsh(P)
        self.assertAlmostEqual(sorted([ball.width, ball.height])[0], 2.0 / np.sqrt(w[1]), places=12)
        self.assertAlmostEqual(sorted([ball.width, ball.height])[1], 2.0 / np.sqrt(w[0]), places=12)
        # Its bounding box, r sqrt((P^-1)_ii), is inside the limits.
        half = np.sqrt(np.diag(np.linalg.inv(P)))
        self.assertTrue(contains(ax.get_xlim(), -half[0], half[0]))
        self.assertTrue(contains(ax.get_ylim(), -half[1], half[1]))
        (disks,) = by_gid(ax, "eps-disks")
        self.assertEqual(len(disks.get_paths()), cover.count)

    def test_three_d_cover(self):
        cover = sc.lattice_cover(radius=1.0, eps=0.4, dim=3)
        ax = sc.plot.plot_cover(cover)
        self.assertEqual(ax.name, "3d")
        (centres,) = by_gid(ax, "centers")
        self.assertEqual(len(centres.get_offsets()), cover.count)
        self.assertEqual(len(by_gid(ax, "ball")), 1)
        for limits in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim()):
            self.assertTrue(contains(limits, -1.0, 1.0))
        # Projected on two coordinates: a 2-D drawing with one disk per centre.
        fig, flat = plt.subplots()
        sc.plot.plot_cover(cover, flat, dims=(0, 2))
        (disks,) = by_gid(flat, "eps-disks")
        self.assertEqual(len(disks.get_paths()), cover.count)
        self.assertTrue(contains(flat.get_xlim(), -1.0, 1.0))
        # 3-D axes without dims are needed, and 2-D ones with them.
        with self.assertRaisesRegex(ValueError, r"^ax: .*3-D axes"):
            sc.plot.plot_cover(cover, flat)
        with self.assertRaisesRegex(ValueError, r"^ax: expected 2-D axes"):
            sc.plot.plot_cover(sc.lattice_cover(radius=1.0, eps=0.4, dim=2), ax)

    def test_bad_arguments_are_named(self):
        four = sc.lattice_cover(radius=1.0, eps=0.6, dim=4)
        with self.assertRaisesRegex(ValueError, r"^cover: plot_cover draws 2-D and 3-D covers, got a 4-D cover"):
            sc.plot.plot_cover(four)
        with self.assertRaisesRegex(TypeError, r"^cover: expected a spherecover.BallCover, got ndarray"):
            sc.plot.plot_cover(np.zeros((13, 2)))
        cover = sc.lattice_cover(radius=R2, eps=EPS, dim=2)
        with self.assertRaisesRegex(TypeError, r"^ax: expected a matplotlib Axes .*got str"):
            sc.plot.plot_cover(cover, "axes")
        with self.assertRaisesRegex(ValueError, r"^dims: expected two distinct coordinate indices in \[0, 2\)"):
            sc.plot.plot_cover(cover, dims=(0, 2))
        with self.assertRaisesRegex(TypeError, r"^dims: expected two integer"):
            sc.plot.plot_cover(cover, dims=(0.0, 1.0))
        with self.assertRaisesRegex(TypeError, r"^disk_kw: expected a dict"):
            sc.plot.plot_cover(cover, disk_kw="red")
        # Nothing was drawn by the refused calls.
        self.assertEqual(plt.get_fignums(), [])


@unittest.skipIf(matplotlib is None, "matplotlib is not installed")
class PlotClosedLoopTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # The paper's example (Sec. V) over 5 horizons, with the centred cover.
        cls.world = sc.SphereWorld.paper_example()
        policy = sc.FeedbackPolicy(sc.single_integrator(2, 0.1), sc.navigation_feedback_law(cls.world, 2.3, 0.01),
                                   0.005)
        mpc = sc.RobustCoverMpc(policy, delta=0.1, eps=EPS, lipschitz=3.0, cover="centered", lattice="A2*",
                                threads=1)
        cls.result = sc.run_closed_loop(mpc, sc.paper_perturbation([0.4, 0.6], 0.1), [0.4, 0.6], horizons=5,
                                        world=cls.world)

    def tearDown(self):
        plt.close("all")

    def test_trajectory_mouths_and_world(self):
        r = self.result
        fig, ax = plt.subplots()
        self.assertIs(sc.plot.plot_closed_loop(r, ax, world=self.world, covers=[0, 1]), ax)
        (line,) = by_gid(ax, "trajectory")
        np.testing.assert_array_equal(np.column_stack(line.get_data()), r.trajectory[1])
        self.assertEqual(len(by_gid(ax, "nominal")), len(r.horizons))
        (mouths,) = by_gid(ax, "mouths")
        self.assertEqual(len(mouths.get_paths()), len(r.boundaries))
        (covers,) = by_gid(ax, "covers")
        self.assertEqual(len(covers.get_paths()), len(r.horizons[0].cover_centers) + len(r.horizons[1].cover_centers))
        (obstacles,) = by_gid(ax, "obstacles")
        self.assertEqual(len(obstacles.get_paths()), len(self.world.obstacles))
        self.assertEqual(len(by_gid(ax, "workspace")), 1)
        # The view holds the workspace (the unit disk).
        self.assertTrue(contains(ax.get_xlim(), -1.0, 1.0) and contains(ax.get_ylim(), -1.0, 1.0))
        fig.canvas.draw()

    def test_zoom_holds_the_mouths(self):
        r = self.result
        ax = sc.plot.plot_closed_loop(r, covers=True, nominal=False)
        self.assertEqual(by_gid(ax, "nominal"), [])
        (covers,) = by_gid(ax, "covers")
        self.assertEqual(len(covers.get_paths()), sum(len(h.cover_centers) for h in r.horizons))
        for b in r.boundaries:
            self.assertTrue(contains(ax.get_xlim(), b.predicted[0] - b.tube_radius, b.predicted[0] + b.tube_radius))
            self.assertTrue(contains(ax.get_ylim(), b.predicted[1] - b.tube_radius, b.predicted[1] + b.tube_radius))
        (measured,) = by_gid(ax, "measured")
        np.testing.assert_array_equal(np.column_stack(measured.get_data()), [b.measured for b in r.boundaries])

    def test_metric_mouths_are_its_ellipses(self):
        P = np.array([[2.0, 0.3], [0.3, 1.0]])
        policy = sc.FeedbackPolicy(sc.single_integrator(2, 0.1), sc.navigation_feedback_law(self.world, 2.3, 0.01),
                                   0.005)
        mpc = sc.RobustCoverMpc(policy, delta=0.1, eps=EPS, lipschitz=3.0, cover="centered", lattice="A2*",
                                threads=1, metric=P)
        r = sc.run_closed_loop(mpc, sc.paper_perturbation([0.4, 0.6], 0.1), [0.4, 0.6], horizons=3)
        ax = sc.plot.plot_closed_loop(r, covers=[1])
        (mouths,) = by_gid(ax, "mouths")
        self.assertEqual(len(mouths.get_paths()), len(r.boundaries))
        # The last mouth's extent is r sqrt((P^-1)_ii) about the predicted
        # state (a PatchCollection holds its paths in data coordinates; they
        # are Bezier arcs, a few 1e-6 of its size away from the ellipse).
        b = r.boundaries[-1]
        half = b.tube_radius * np.sqrt(np.diag(np.linalg.inv(P)))
        extent = mouths.get_paths()[-1].get_extents()
        np.testing.assert_allclose([extent.x0, extent.y0], b.predicted - half, rtol=0, atol=1e-4 * b.tube_radius)
        np.testing.assert_allclose([extent.x1, extent.y1], b.predicted + half, rtol=0, atol=1e-4 * b.tube_radius)
        self.assertTrue(contains(ax.get_xlim(), b.predicted[0] - half[0], b.predicted[0] + half[0]))

    def test_bad_arguments_are_named(self):
        r = self.result
        with self.assertRaisesRegex(TypeError, r"^result: expected a spherecover.ClosedLoopResult"):
            sc.plot.plot_closed_loop(r.trajectory)
        with self.assertRaisesRegex(TypeError, r"^world: expected a spherecover.SphereWorld"):
            sc.plot.plot_closed_loop(r, world="paper")
        with self.assertRaisesRegex(ValueError, r"^world: plot_closed_loop draws a 2-D SphereWorld, got a 3-D"):
            sc.plot.plot_closed_loop(r, world=sc.SphereWorld([0.0, 0.0, 0.0], 1.0))
        with self.assertRaisesRegex(ValueError, r"^dims: expected two distinct"):
            sc.plot.plot_closed_loop(r, dims=(1, 1))
        with self.assertRaisesRegex(ValueError, r"^covers: horizon index 7 is outside \[0, 5\)"):
            sc.plot.plot_closed_loop(r, covers=[7])
        with self.assertRaisesRegex(TypeError, r"^covers: expected True, False or horizon indices"):
            sc.plot.plot_closed_loop(r, covers=2)
        self.assertEqual(plt.get_fignums(), [])


class WithoutMatplotlibTest(unittest.TestCase):
    def test_package_imports_and_the_error_names_matplotlib(self):
        # A child interpreter in which importing matplotlib fails.
        code = "\n".join([
            "import sys",
            "class Block:",
            "    def find_spec(self, name, path=None, target=None):",
            "        if name == 'matplotlib' or name.startswith('matplotlib.'):",
            "            raise ImportError('no matplotlib here')",
            "sys.meta_path.insert(0, Block())",
            "import spherecover as sc",
            "cover = sc.lattice_cover(radius=1.0, eps=0.5, dim=2)",
            "try:",
            "    sc.plot.plot_cover(cover)",
            "except ImportError as e:",
            "    print('ImportError:', e)",
            "assert 'matplotlib' not in sys.modules",
        ])
        proc = subprocess.run([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              text=True, env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))
        self.assertEqual(proc.returncode, 0, proc.stdout)
        self.assertIn("ImportError: spherecover.plot needs matplotlib", proc.stdout)


if __name__ == "__main__":
    unittest.main()
