# Copyright 2026 The spherecover Authors.
"""Requests that would run for hours or exhaust memory are refused at once
(issue 26; README.md: beyond an hour's estimate, a request is refused with
the estimate), from Python as from the program.

Oracle: the refusal comes within a second (the work itself would take hours
or, for max_points, allocate beyond memory), and its message names the
option and gives the estimate."""
import time
import unittest

import spherecover as sc

ESTIMATE = r"would take about [0-9.]+e\+[0-9]+ s \(estimate"


class CostCapTest(unittest.TestCase):
    def refused(self, pattern, call):
        start = time.monotonic()
        with self.assertRaisesRegex(sc.InvalidArgumentError, pattern):
            call()
        # Generous for the instrumented builds, which run these bindings too.
        self.assertLess(time.monotonic() - start, 20.0)

    def test_offset_search_in_8d(self):
        self.refused("placement 'optimized'.*" + ESTIMATE,
                     lambda: sc.lattice_cover(radius=4.0, eps=1.0, dim=8, placement="optimized"))
        self.refused("placement 'optimized'.*" + ESTIMATE,
                     lambda: sc.count_lattice_cover(4.0, 1.0, dim=8, placement="optimized"))

    def test_many_optimization_starts(self):
        self.refused("optimization_starts 1000000.*" + ESTIMATE,
                     lambda: sc.lattice_cover(radius=4.0, eps=1.0, dim=4, placement="optimized",
                                              optimization_starts=10**6))

    def test_huge_max_points(self):
        self.refused("max_points: at most 50000000",
                     lambda: sc.lattice_cover(radius=1000.0, eps=1.0, dim=3, max_points=10**12))

    def test_refinement(self):
        self.refused("starts = 100000.*" + ESTIMATE,
                     lambda: sc.minimal_covering_radius(2, 50, starts=100000))
        self.refused("FewerBalls.*hops = 100000.*" + ESTIMATE,
                     lambda: sc.fewer_balls(3.0, 1.0, dim=2, starts=100000, hops=100000))

    def test_adversarial_search(self):
        self.refused("random_starts = 100000000.*" + ESTIMATE,
                     lambda: sc.adversarial_covering_search(sc.lattice("E8"), random_starts=10**8))

    def test_small_requests_still_run(self):
        cover = sc.lattice_cover(radius=2.0, eps=1.0, dim=2, placement="optimized")
        self.assertGreater(len(cover), 0)
        self.assertGreater(len(sc.count_lattice_cover(40.0, 1.0, dim=3)), 0)


if __name__ == "__main__":
    unittest.main()
