// Copyright 2026 The spherecover Authors.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "cover/cell_geometry_internal.h"
#include "cover/certify_internal.h"
#include "cover/placement_internal.h"
#include "spherecover/core/error.h"

namespace spherecover::internal {

double PlacementEps(const Ball& ball, double eps_in, const Eigen::MatrixXd& lt, const char* who) {
  // An ellipsoid's cover is built in the coordinates of P's computed
  // Cholesky factor, where the P-norm is known to a relative alpha: built at
  // eps' with eps' (1 + alpha) + alpha (R + 2 eps) = eps, it covers at eps
  // in the true norm (MetricGapBound).
  double eps = eps_in;
  if (!ball.euclidean()) {
    double alpha;
    try {
      alpha = MetricAllowance(ball);
    } catch (const InvalidArgumentError& e) {
      throw InvalidArgumentError(std::string(who) + ": " + e.what());
    }
    eps = (eps_in - alpha * (ball.radius + 2.0 * eps_in)) / (1.0 + alpha);
    if (!(eps >= 0.5 * eps_in)) {
      std::ostringstream os;
      os << std::setprecision(3) << who << ": ball.P's rounding allowance " << alpha
         << " times R / eps = " << ball.radius / eps_in
         << " leaves no room for eps: rescale the coordinates so that P is better "
         << "conditioned, or cover a smaller ball";
      throw InvalidArgumentError(os.str());
    }
  }
  const double offset = ball.center.size() == 0 ? 0.0 : ball.center.cwiseAbs().maxCoeff();
  if (offset == 0.0) return eps;
  const int n = ball.dim();
  double lt_norm = 1.0, back_norm = 1.0;
  if (!ball.euclidean()) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(lt);
    lt_norm = svd.singularValues()(0);
    back_norm = 1.0 / svd.singularValues()(n - 1);
  }
  const double M = offset + back_norm * (ball.radius + 2.0 * eps);
  const double ulp = std::nextafter(M, std::numeric_limits<double>::infinity()) - M;
  const double delta = lt_norm * std::sqrt(static_cast<double>(n)) * 0.5 * ulp;
  constexpr double kAbsorbed = 1e-13, kUnresolved = 1e-6;
  if (!(delta > kAbsorbed * eps)) return eps;
  if (!(delta <= kUnresolved * eps)) {
    std::ostringstream os;
    os.precision(17);
    os << who << ": ball.center (largest |coordinate| " << offset
       << ") is too far from the origin for eps = " << eps << ": doubles there are " << ulp
       << " apart, so storing a centre moves it by up to " << delta << " (more than "
       << std::setprecision(6) << kUnresolved << " eps); translate the problem nearer the origin";
    throw InvalidArgumentError(os.str());
  }
  return eps - delta;
}

void NormFrame(const Ball& ball, Eigen::MatrixXd* lt, Eigen::MatrixXd* back) {
  const int n = ball.dim();
  *lt = ball.euclidean()
            ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n))
            : Eigen::MatrixXd(Eigen::LLT<Eigen::MatrixXd>(ball.P).matrixL().transpose());
  *back = ball.euclidean() ? *lt : Eigen::MatrixXd(lt->inverse());
}

}  // namespace spherecover::internal

namespace spherecover {

// The cost model of the lattice covers. Fitted to CountLatticeCover and
// MakeLatticeCover on one core of the project's machine (Release, commit
// 4fcf53b, the cell geometry already cached), with the candidates c =
// V_n (R/eps + 1)^n rho^n / sqrt(det) (the clip's enumeration bound, as
// lattice_cover.cc estimates it), m the rows of the cell and the shell s =
// 1 - ((R/eps - 1) / (R/eps + 1))^n, the fraction of the candidates near
// the sphere that need the distance-to-cell solve:
//  - a clip costs c (40 + 2 m n s) ns with the exact cell (n <= 12). The
//    centred counts measured 27-45 ns a candidate in 2-D and 3-D, 108-257
//    in 4-D and 5-D (D5 at R/eps = 10: 1417, its rational tie checks), 385
//    and 623 (E6*, SC6), 547 (E7*), 2772 (E8), 5387 (SC8), 2642 (A8*),
//    11885 (A10*) and 68107 (A12*, m = 8190), for 0.3-3.3 times the model;
//    the clips of the offset search, which also solve for the tie-break's
//    slack, 36-67 (2-D), 103-183 (3-D), 500 (A4*), 1218 (A5*), 1555 (SC6)
//    and 5972 (SC8) ns, for 0.5-1.5 times it;
//  - with the superset cell of n > 12, whose candidates near the sphere are
//    settled by cutting planes from the decoder, c (50 + (0.05 m n + 3000)
//    s) ns: A13* 3150, A16* 3550, A20* 400 and the Leech lattice 15500 ns a
//    candidate actually enumerated (the bound c is up to 14 times the
//    actual count there, so the model errs high);
//  - the offset search makes 12.5 x 2n clips from each of its
//    optimization_starts + 2 starts (the centred and the deep-hole offset):
//    measured 11.6-14.4 x 2n in 2-D to 8-D with 0 to 24 random starts; at
//    most max_clips when that is set;
//  - MakeLatticeCover also stores each centre, its point and the deep-hole
//    witness search: (0.1 + 0.1 n) us a candidate (measured 0.4 us in 3-D
//    at R/eps = 40, 10^5 centres);
//  - beyond 4 max_points candidates nothing is clipped: MakeLatticeCover
//    refuses, and CountLatticeCover samples estimate_paths descents, about
//    2 us a level (the Leech lattice: 4000 descents, 0.17 s).

double LatticeCoverSeconds(const Ball& ball, double eps, const Lattice& lattice,
                           const LatticeCoverOptions& options, bool builds_cover) {
  const int n = lattice.dim();
  const auto& cr = lattice.covering_radius();
  if (ball.dim() != n || !std::isfinite(eps) || !(eps > 0) || !std::isfinite(ball.radius) ||
      !(ball.radius > 0) || !cr || !(cr->squared > 0) || !options.IsValid(nullptr)) {
    return 0.0;
  }
  if (cr->certificate != RadiusCertificate::kComputed &&
      cr->certificate != RadiusCertificate::kLiterature &&
      cr->certificate != RadiusCertificate::kUpperBound) {
    return 0.0;
  }
  const double ratio = ball.radius / eps;
  const double log_candidates = std::log(UnitBallVolume(n)) +
                                n * std::log((ratio + 1.0) * std::sqrt(cr->squared)) -
                                0.5 * std::log(lattice.det());
  const double budget = static_cast<double>(options.max_points);
  if (!(log_candidates <= std::log(4.0 * budget))) {
    return 2e-6 * static_cast<double>(options.estimate_paths) * n;
  }
  const double clipped = std::min(std::exp(log_candidates), budget);
  const auto cell = internal::CachedCellGeometry(lattice);
  const double m = static_cast<double>(cell->normals.rows());
  const double shell = 1.0 - std::pow(std::max(0.0, (ratio - 1.0) / (ratio + 1.0)), n);
  const double per_candidate =
      cell->exact_cell ? 40e-9 + 2e-9 * m * n * shell : 50e-9 + (0.05e-9 * m * n + 3e-6) * shell;
  double clips = 1.0;
  if (options.placement == LatticeCoverOptions::Placement::kOptimized) {
    clips += 12.5 * 2.0 * n * (options.optimization_starts + 2.0);
    if (options.max_clips > 0)
      clips = std::min(clips, 1.0 + static_cast<double>(options.max_clips));
  }
  const double store = builds_cover ? (0.1e-6 + 0.1e-6 * n) * clipped : 0.0;
  return clips * clipped * per_candidate + store;
}

double RankLatticesSeconds(const Ball& ball, double eps, const Catalog& catalog,
                           const LatticeCoverOptions& options) {
  double seconds = 0.0;
  for (const Lattice* lattice : CertifiedLattices(catalog, ball.dim())) {
    seconds += LatticeCoverSeconds(ball, eps, *lattice, options, /*builds_cover=*/false);
  }
  return seconds;
}

}  // namespace spherecover
