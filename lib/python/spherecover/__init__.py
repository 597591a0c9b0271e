# Copyright 2026 The spherecover Authors.
"""spherecover: ball covers from the best known covering lattices, for robust MPC.

Python bindings of the C++ library (docs/python.md). Everything but the plots
lives in the compiled extension ``spherecover._spherecover`` and is
re-exported here:

- lattices: ``catalog()``, ``lattice(name, dim=None)``, ``best_covering(n)``,
  ``Lattice(gram)``; decoders: ``decoder(lattice).closest(points)``;
- covers: ``Ball``, ``lattice_cover``, ``count_lattice_cover``,
  ``verify_cover``, ``certify_exact``, ``certify_empirical``,
  ``minimal_covering_radius``, ``fewer_balls``, ``fewer_balls_from``, ``read_cover``/``write_cover``;
- tubes: ``tube_radius``, ``steady_state_bound``, ``uncovered_radius`` (the rate
  may be negative: a one-sided tube), ``estimate_lipschitz``,
  ``estimate_one_sided_lipschitz``;
- mpc: ``System`` (f(x, u) in Python or C++), ``FeedbackPolicy``,
  ``OcpPolicy`` with ``OcpOptions`` (the optimal control problem (3)),
  ``NominalPolicy`` (subclass it for a policy written in Python),
  ``RobustCoverMpc``, ``run_closed_loop``, ``SphereWorld``,
  ``navigation_feedback_law``, ``paper_perturbation``;
- plots (the module ``spherecover.plot``, pure Python; matplotlib is
  imported only when a function draws): ``plot.plot_cover(cover, ax=None)``
  for 2-D and 3-D covers, ``plot.plot_closed_loop(result, ax=None)`` for a
  ``ClosedLoopResult``.

Errors: ``InvalidArgumentError`` (a ValueError) and ``DataFileError`` (an
OSError and a ValueError) carry the library's messages, which name the
argument (or file and field) and the value.
"""

from ._spherecover import *  # noqa: F401,F403
from ._spherecover import __version__  # noqa: F401

__all__ = [name for name in dir() if not name.startswith("_")]

# After __all__: "from spherecover import *" gives the extension's names, not a
# module named "plot"; spherecover.plot is there after "import spherecover".
from . import plot  # noqa: E402,F401
