// Copyright 2026 The spherecover Authors.
// The checks of a metric P of a weighted norm |x|_P = sqrt(x' P x), shared by
// RobustCoverMpcOptions::metric and LipschitzOptions::metric, so that the
// controller and the estimators accept the same matrices.
#ifndef SPHERECOVER_SRC_MPC_METRIC_INTERNAL_H_
#define SPHERECOVER_SRC_MPC_METRIC_INTERNAL_H_

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <limits>
#include <sstream>
#include <string>

namespace spherecover::mpc::internal {

// Symmetry relative to the largest entry, as Ball::Validate tests an
// ellipsoid's P, so that a metric accepted here is one its ellipsoid covers
// accept.
inline constexpr double kMetricSymmetryTolerance = 1e-12;

// "[[a, b], [c, d]] (2x2" for the messages (the caller closes the bracket).
inline std::string MetricText(const Eigen::MatrixXd& m) {
  std::ostringstream os;
  os.precision(17);
  os << '[';
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    os << (i ? ", [" : "[");
    for (Eigen::Index j = 0; j < m.cols(); ++j) os << (j ? ", " : "") << m(i, j);
    os << ']';
  }
  os << "] (" << m.rows() << "x" << m.cols();
  return os.str();
}

// Empty if m is empty (the Euclidean norm) or square, finite, symmetric to
// kMetricSymmetryTolerance and positive definite (every pivot of the LDLT
// factorisation of its symmetric part > 0); else the rule it violates.
inline std::string MetricViolation(const Eigen::MatrixXd& m) {
  if (m.rows() == 0 && m.cols() == 0) return "";
  if (m.rows() != m.cols() || m.rows() == 0)
    return "must be square, n x n for the state dimension n, or empty";
  if (!m.allFinite()) return "must be finite";
  const double scale = m.cwiseAbs().maxCoeff();
  const double asymmetry = (m - m.transpose()).cwiseAbs().maxCoeff();
  std::ostringstream os;
  if (asymmetry > kMetricSymmetryTolerance * scale) {
    os << "must be symmetric: max |P - P'| = " << asymmetry << " exceeds "
       << kMetricSymmetryTolerance << " max |P| = " << kMetricSymmetryTolerance * scale;
    return os.str();
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(0.5 * (m + m.transpose()));
  const double pivot = ldlt.info() == Eigen::Success ? ldlt.vectorD().minCoeff()
                                                     : std::numeric_limits<double>::quiet_NaN();
  if (!(pivot > 0.0)) {
    os << "must be positive definite; the smallest pivot of its LDLT factorisation is " << pivot;
    return os.str();
  }
  return "";
}

}  // namespace spherecover::mpc::internal

#endif  // SPHERECOVER_SRC_MPC_METRIC_INTERNAL_H_
