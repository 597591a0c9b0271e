// Copyright 2026 The spherecover Authors.
// Adversarial search for far points: a lower bound on the covering radius.
//
// f(x) = min over lattice points s of |x - s| is what the search maximises.
// It is the minimum of finitely many smooth functions near any x, so its
// steepest ascent direction is the minimum-norm element of the convex hull
// of the unit vectors (x - s) / |x - s| over the (nearly) active s (Clarke's
// generalised gradient of a pointwise minimum; see e.g. Demyanov &
// Malozemov, "Introduction to Minimax", 1974, ch. 2). That element is zero
// exactly at a vertex of the Voronoi cell reached from inside, a local
// maximum (a hole). The active set is grown from the decoder's answers at
// rejected trial points, which are the points that became nearer.
#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "spherecover/core/error.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover {

bool AdversarialOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (random_starts < 1) {
    os << "options.random_starts must be >= 1, got " << random_starts;
  } else if (ascent_iterations < 0) {
    os << "options.ascent_iterations must be >= 0, got " << ascent_iterations;
  } else {
    return true;
  }
  if (why) *why = os.str();
  return false;
}
namespace {

// A double uniform in [0, 1) from the top 53 bits of one 64-bit draw: the
// engine's output sequence is fixed by the standard, this mapping is ours,
// so the search is identical on every standard library (unlike
// std::uniform_real_distribution).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Minimum-norm point of the convex hull of the m unit vectors g_0..g_{m-1}
// (Gilbert's algorithm, IEEE Trans. Autom. Control 11 (1966), with exact
// line search), written into w (n doubles). g holds the vectors one after
// another (g + k n is g_k).
//
// The iterate is kept as convex weights over the vectors, w = sum lambda_k
// g_k, so that the dot products g_k . w needed to pick the next vertex follow
// by a rank-one update from the column K e_b of the Gram matrix K = G^T G:
// each iteration costs O(m) instead of the O(nm) of recomputing G^T w. The
// columns are computed on first use and kept (Gilbert's algorithm returns
// to the same few vertices), so the whole call costs at most O(m^2 n), and
// usually much less. No allocation: every buffer is the caller's (this runs
// once per ascent step, and instrumented builds pay dearly for allocation).
// The hull is small (at most 4n + 4 points) and only a direction is needed,
// so a fixed number of iterations suffices.
struct HullWorkspace {
  std::vector<double> gram;  // m x m, column b valid if have_column[b]
  std::vector<char> have_column;
  std::vector<double> dots;     // g_k . w
  std::vector<double> weights;  // lambda
  void Reserve(std::size_t m) {
    gram.resize(m * m);
    have_column.resize(m);
    dots.resize(m);
    weights.resize(m);
  }
};

double Dot(const double* a, const double* b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

void MinNormInHull(const double* g, int n, int m, HullWorkspace& ws, double* w) {
  const std::size_t mm = static_cast<std::size_t>(m);
  double* const gram = ws.gram.data();
  double* const dots = ws.dots.data();
  double* const weights = ws.weights.data();
  std::fill(ws.have_column.begin(), ws.have_column.begin() + m, 0);
  auto column = [&](int b) -> const double* {
    double* col = gram + static_cast<std::size_t>(b) * mm;
    if (!ws.have_column[static_cast<std::size_t>(b)]) {
      const double* gb = g + static_cast<std::size_t>(b) * n;
      for (int k = 0; k < m; ++k) col[k] = Dot(g + static_cast<std::size_t>(k) * n, gb, n);
      ws.have_column[static_cast<std::size_t>(b)] = 1;
    }
    return col;
  };
  // Start at g_0: lambda = e_0, dots = K e_0, |w|^2 = K_00.
  const double* k0 = column(0);
  for (int k = 0; k < m; ++k) {
    dots[k] = k0[k];
    weights[k] = 0.0;
  }
  weights[0] = 1.0;
  double ww = k0[0];
  for (int iter = 0; iter < 200; ++iter) {
    int best = 0;
    for (int k = 1; k < m; ++k)
      if (dots[k] < dots[best]) best = k;
    const double gap = ww - dots[best];
    if (gap <= 1e-14 * std::max(1.0, ww)) break;
    const double* kb = column(best);
    // d = g_b - w: |d|^2 = K_bb - 2 g_b.w + |w|^2, and w.d = g_b.w - |w|^2.
    const double dd = kb[best] - 2.0 * dots[best] + ww;
    if (dd <= 0) break;
    const double t = std::clamp(gap / dd, 0.0, 1.0);
    ww = ww - 2.0 * t * gap + t * t * dd;
    for (int k = 0; k < m; ++k) {
      dots[k] += t * (kb[k] - dots[k]);
      weights[k] *= 1.0 - t;
    }
    weights[best] += t;
  }
  for (int i = 0; i < n; ++i) w[i] = 0.0;
  for (int k = 0; k < m; ++k) {
    if (weights[k] == 0.0) continue;
    const double* gk = g + static_cast<std::size_t>(k) * n;
    for (int i = 0; i < n; ++i) w[i] += weights[k] * gk[i];
  }
}

void CheckArguments(const Lattice& lattice, const ClosestPointDecoder& decoder,
                    const AdversarialOptions& options) {
  const int n = lattice.dim();
  if (decoder.dim() != n) {
    std::ostringstream os;
    os << "AdversarialCoveringSearch: decoder.dim() = " << decoder.dim()
       << " differs from lattice.dim() = " << n << " (the decoder must work in the Cholesky frame)";
    throw InvalidArgumentError(os.str());
  }
  if (std::string why; !options.IsValid(&why))
    throw InvalidArgumentError("AdversarialCoveringSearch: " + why);
}

// Nodes the generic decoder (Schnorr-Euchner enumeration on an LLL-reduced
// basis) visits for a query at distance r from the lattice, by the
// Gaussian heuristic: sum over levels k of V_k r^k / (R_{n-k} ... R_{n-1}),
// with R the Gram-Schmidt lengths (Hanrot & Stehle, "Improved analysis of
// Kannan's shortest lattice vector algorithm", CRYPTO 2007, sec. 2). The
// ascent's queries end at holes, at most the covering radius rho away, so
// r = rho. Without a known rho (a lattice being built, a user's file), r is
// the geometric mean of the two bounds rho >= (sqrt(det) / V_n)^(1/n) (a
// thickness of at least 1) and rho <= |diag R| / 2 (Babai): for the
// catalog's lattices with the generic decoder that puts the node count
// within 0.14 to 23 times the count at rho (A19^2, Lambda23*), where
// Babai's bound alone gave up to 12000 times (Lambda23*: 470 for Lambda23,
// whose regeneration searches before its rho is known). Thick lattices
// (Z^n, whose rho is Babai's bound) come out lower, down to 1/500 for Z^24.
double GenericDecodeNodes(const Lattice& lattice) {
  const Eigen::MatrixXd M = lattice.basis() * LllReduce(lattice.gram()).cast<double>();
  const Eigen::MatrixXd R = Eigen::HouseholderQR<Eigen::MatrixXd>(M).matrixQR();
  const int n = lattice.dim();
  const auto& cr = lattice.covering_radius();
  const double upper = 0.5 * R.diagonal().norm();
  const double lower = std::pow(std::sqrt(lattice.det()) / UnitBallVolume(n), 1.0 / n);
  const double r = cr && cr->squared > 0 ? std::sqrt(cr->squared) : std::sqrt(lower * upper);
  double log_prod = 0.0, nodes = 0.0;
  for (int k = 1; k <= n; ++k) {
    log_prod += std::log(std::fabs(R(n - k, n - k)));
    nodes += std::exp(std::log(UnitBallVolume(k)) + k * std::log(r) - log_prod);
  }
  return nodes;
}

}  // namespace

// The cost model, fitted on one core of the project's machine (Release,
// commit 4fcf53b), 20 or 200 starts of the catalog lattices:
//  - decoder calls per start: 1 + min(ascent_iterations, 20 + 20 n), the
//    ascent ending earlier in low dimensions (measured 46-49 in 2-D, 87 in
//    4-D, 124-151 in 6-D, 137-139 in 7-D, 138-182 in 8-D, 169 in 9-D,
//    195-201 from 11-D on; at most 201 with the default 200 iterations);
//  - a call: 0.5 + 0.4 n us of the ascent's own work (the active set, up to
//    4n + 4 points, and its hull) and the fast decoders (measured 0.4-0.6
//    us in 2-D, 1.3 in 4-D, 2.4-4.1 in 8-D, 4.7-7.6 in 16-D, 5.2-10.4 in
//    24-D: Zn, Dn, Dn*, An, An*, E8 and the Leech hexacode decoder); the
//    generic decoder adds 0.013 us a node of GenericDecodeNodes (measured
//    0.0096-0.017 us for the lattices whose nodes dominate: A19^2, A21^2,
//    Lambda22, Lambda23, and their duals, 57 us to 17.5 ms a call).
double AdversarialSearchSeconds(const Lattice& lattice, const ClosestPointDecoder& decoder,
                                const AdversarialOptions& options) {
  CheckArguments(lattice, decoder, options);
  const int n = lattice.dim();
  const double calls = 1.0 + std::min(options.ascent_iterations, 20 + 20 * n);
  double per_call = 0.5e-6 + 0.4e-6 * n;
  if (decoder.name() == "generic") per_call += 0.013e-6 * GenericDecodeNodes(lattice);
  return static_cast<double>(options.random_starts) * calls * per_call;
}

AdversarialResult AdversarialCoveringSearch(const Lattice& lattice,
                                            const ClosestPointDecoder& decoder,
                                            const AdversarialOptions& options) {
  const double estimate =
      AdversarialSearchSeconds(lattice, decoder, options);  // checks the arguments
  if (estimate > kMaxAdversarialSeconds) {
    std::ostringstream os;
    os.precision(2);
    os << "AdversarialCoveringSearch: options.random_starts = " << options.random_starts
       << " with ascent_iterations = " << options.ascent_iterations << " on '" << lattice.name()
       << "' (dimension " << lattice.dim() << ", decoder " << decoder.name()
       << ") would take about " << estimate << " s (estimate; the limit kMaxAdversarialSeconds is "
       << kMaxAdversarialSeconds
       << " s): use fewer random_starts, or several searches with other seeds";
    throw InvalidArgumentError(os.str());
  }
  const int n = lattice.dim();

  const Eigen::MatrixXd& basis = lattice.basis();
  // Length scale det^(1/n), the size of a cell of unit-volume shape: the
  // first step is a quarter of it, and the ascent stops when the step has
  // shrunk below 1e-9 of it (the distance is then resolved far beyond what
  // a lower bound needs).
  const double scale = std::pow(lattice.det(), 0.5 / n);
  const double min_step = 1e-9 * scale;
  // Points of the active set: at most this many, farthest dropped first.
  const std::size_t max_active = static_cast<std::size_t>(4 * n + 4);

  std::mt19937_64 rng(options.seed);
  AdversarialResult result;
  result.seed = options.seed;
  result.point = Eigen::VectorXd::Zero(n);
  result.max_distance_squared = -1.0;

  // Every buffer is allocated once, here: the ascent below runs some
  // hundred thousand steps for a catalog entry, and under the sanitizers
  // (docs/reliability.md) allocation and Eigen temporaries cost more than
  // the decoder. Points are stored one after another, n doubles each.
  const std::size_t nn = static_cast<std::size_t>(n);
  std::vector<double> active((max_active + 1) * nn), spare((max_active + 1) * nn);
  std::vector<double> g((max_active + 1) * nn);
  std::vector<double> order_distance(max_active + 1);
  std::vector<int> order(max_active + 1);
  HullWorkspace ws;
  ws.Reserve(max_active + 1);
  std::vector<double> x(nn), p(nn), trial(nn), q(nn), dir(nn), u(nn);
  auto distance_squared = [n](const double* a, const double* b) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return s;
  };
  auto point = [&](std::size_t k) { return active.data() + k * nn; };
  for (std::int64_t start = 0; start < options.random_starts; ++start) {
    for (int i = 0; i < n; ++i) u[i] = Uniform01(rng);
    // Uniform in the fundamental parallelepiped: x = B u.
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += basis(i, j) * u[j];
      x[i] = s;
    }
    decoder.ClosestUnchecked(x.data(), p.data());
    ++result.samples;
    double d2 = distance_squared(x.data(), p.data());
    std::copy(p.begin(), p.end(), active.begin());
    std::size_t m = 1;
    double step = 0.25 * scale;
    for (int it = 0; it < options.ascent_iterations && step > min_step; ++it) {
      // Keep the points that could become nearest within one step.
      const double reach = std::sqrt(d2) + 2.0 * step;
      std::size_t kept = 0;
      for (std::size_t k = 0; k < m; ++k) {
        if (std::sqrt(distance_squared(x.data(), point(k))) > reach) continue;
        if (kept != k) std::copy(point(k), point(k) + nn, point(kept));
        ++kept;
      }
      m = kept;
      if (m == 0) {
        std::copy(p.begin(), p.end(), active.begin());
        m = 1;
      }
      for (std::size_t k = 0; k < m; ++k) {
        double* gk = g.data() + k * nn;
        const double* s = point(k);
        for (int i = 0; i < n; ++i) gk[i] = x[i] - s[i];
        const double len = std::sqrt(Dot(gk, gk, n));
        if (len > 0)
          for (int i = 0; i < n; ++i) gk[i] /= len;
      }
      MinNormInHull(g.data(), n, static_cast<int>(m), ws, dir.data());
      const double dir_norm = std::sqrt(Dot(dir.data(), dir.data(), n));
      if (dir_norm < 1e-9) {
        // No ascent direction for this active set: either x is a local
        // maximum (a hole), or the set holds points that are only nearly
        // active. Shrinking the step shrinks the set to the truly active
        // points; at a hole it ends the ascent.
        step *= 0.5;
        continue;
      }
      const double scale_dir = step / dir_norm;
      for (int i = 0; i < n; ++i) trial[i] = x[i] + scale_dir * dir[i];
      decoder.ClosestUnchecked(trial.data(), q.data());
      ++result.samples;
      const double trial_d2 = distance_squared(trial.data(), q.data());
      if (trial_d2 > d2) {
        x.swap(trial);
        std::copy(q.begin(), q.end(), p.begin());
        d2 = trial_d2;
        step *= 1.5;
      } else {
        step *= 0.5;
      }
      // Either way q is a point that is (or was about to be) nearest.
      bool known = false;
      for (std::size_t k = 0; k < m && !known; ++k)
        known = distance_squared(point(k), q.data()) <= 1e-18 * scale * scale;
      if (!known) {
        std::copy(q.begin(), q.end(), point(m));
        ++m;
        if (m > max_active) {
          // Drop the farthest from x.
          for (std::size_t k = 0; k < m; ++k) {
            order[k] = static_cast<int>(k);
            order_distance[k] = distance_squared(x.data(), point(k));
          }
          std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(m),
                    [&](int a, int b) {
                      return order_distance[static_cast<std::size_t>(a)] <
                             order_distance[static_cast<std::size_t>(b)];
                    });
          for (std::size_t k = 0; k < max_active; ++k)
            std::copy(point(static_cast<std::size_t>(order[k])),
                      point(static_cast<std::size_t>(order[k])) + nn, spare.data() + k * nn);
          active.swap(spare);
          m = max_active;
        }
      }
    }
    if (d2 > result.max_distance_squared) {
      result.max_distance_squared = d2;
      result.point = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
    }
  }
  return result;
}

}  // namespace spherecover
