// Copyright 2026 The spherecover Authors.
// Private pieces of the refinement (refine.cc), exposed for tests.
#ifndef SPHERECOVER_SRC_COVER_REFINE_INTERNAL_H_
#define SPHERECOVER_SRC_COVER_REFINE_INTERNAL_H_

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace spherecover {
namespace internal {

// A critical point of the gap function of centres x (2 x N) over the unit
// disk, for the current Voronoi structure (see refine.h):
//   kVertex:   Voronoi vertex of cells i, j, k inside the disk (circumcentre);
//   kEdge:     point of the unit circle on the bisector of i and j,
//              p = m + (-m.t + sign sqrt((m.t)^2 - |m|^2 + 1)) t with
//              m = (x_i + x_j) / 2, t = perp(x_j - x_i) / |x_j - x_i|;
//   kAntipode: -x_i / |x_i|, inside cell i.
struct CriticalPoint2D {
  enum class Type { kVertex, kEdge, kAntipode };
  Type type = Type::kVertex;
  int i = -1, j = -1, k = -1;
  double sign = 1.0;
  double dist = 0.0;  // |p - x_i|
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
};

// All critical points of every cell (exact Voronoi cells by half-plane
// clipping, O(N^2)). The largest dist is the exact largest gap.
std::vector<CriticalPoint2D> CriticalPoints2D(const Eigen::Matrix2Xd& x);
double Gap2D(const Eigen::Matrix2Xd& x);

// One sweep of the Chebyshev-centre iteration (every centre to the centre of
// the minimal enclosing circle of its cell clipped to the disk; arcs sampled
// at `arc_samples` points). Returns the largest move.
double ChebyshevSweep2D(Eigen::Matrix2Xd* x, int arc_samples = 128);

// Ceres polish of the epigraph problem on the critical-point structure;
// returns the exact gap of the polished centres (never worse than on entry:
// the best iterate is kept).
double Polish2D(Eigen::Matrix2Xd* x);

// Smallest enclosing circle of points (Welzl 1991, iterative form).
void MinEnclosingCircle(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d* center,
                        double* radius);

// ---- The exact 3-D search (refine3d.cc) -------------------------------------

// The exact largest gap of centres x (3 x N) over the unit ball, from the
// critical points of every quadruple, triple and pair of centres (O(N^5)).
double Gap3D(const Eigen::Matrix3Xd& x);

// The multi-start search of MinimalCoveringRadius in 3-D (refine.h) for
// `count` centres in the unit ball; returns the best centres and their exact
// gap in *gap, and adds the starts and hops made to *starts_run, *hops_run.
// It stops as soon as the best gap is <= target.
Eigen::MatrixXd BestConfiguration3D(int count, int starts, int hops, int chains, int iterations,
                                    std::uint64_t seed, double* gap, int* starts_run, int* hops_run,
                                    double target = -std::numeric_limits<double>::infinity());

// FewerBalls' warm start in 3-D: the Chebyshev iteration (at most
// `iterations` sweeps) and the exact-gap polish from *x, the polish run to
// convergence when the gap ends within 3 % of target. Returns the exact gap.
double WarmStart3D(Eigen::Matrix3Xd* x, int iterations, double target);

// The centres of x, ordered by the exact gap the others leave (smallest
// first, ties by index): the order in which FewerBalls tries removals.
std::vector<int> RemovalOrder3D(const Eigen::Matrix3Xd& x);

// ---- Shared by refine.cc and refine3d.cc ----------------------------------

constexpr double kRefinePi = 3.14159265358979323846;

// 53-bit uniform in [0, 1) from mt19937_64 (portable, unlike
// std::uniform_real_distribution, so that a seed gives the same cover on
// every platform).
inline double Uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

// A standard normal deviate (Box-Muller) from two Uniform draws.
inline double Normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - Uniform(rng), u2 = Uniform(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kRefinePi * u2);
}

// Penalty residual sqrt(mu) max(0, d - r) of the epigraph polish: zero when
// the distance d to a critical point is within the radius r.
template <typename T>
T Hinge(const T& d, const T& r, double sqrt_mu) {
  const T v = d - r;
  return v > T(0) ? T(sqrt_mu) * v : T(0);
}

// The epigraph's objective residual: the radius r itself.
struct RadiusCost {
  template <typename T>
  bool operator()(const T* r, T* res) const {
    res[0] = r[0];
    return true;
  }
};

}  // namespace internal
}  // namespace spherecover

#endif  // SPHERECOVER_SRC_COVER_REFINE_INTERNAL_H_
