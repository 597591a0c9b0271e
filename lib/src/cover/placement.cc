// Copyright 2026 The spherecover Authors.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "cover/placement_internal.h"
#include "spherecover/core/error.h"

namespace spherecover::internal {

double PlacementEps(const Ball& ball, double eps, const Eigen::MatrixXd& lt, const char* who) {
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
    os << who << ": ball.center (largest |coordinate| " << offset << ") is too far from the origin for eps = " << eps
       << ": doubles there are " << ulp << " apart, so storing a centre moves it by up to " << delta << " (more than "
       << std::setprecision(6) << kUnresolved << " eps); translate the problem nearer the origin";
    throw InvalidArgumentError(os.str());
  }
  return eps - delta;
}

void NormFrame(const Ball& ball, Eigen::MatrixXd* lt, Eigen::MatrixXd* back) {
  const int n = ball.dim();
  *lt = ball.euclidean() ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n))
                         : Eigen::MatrixXd(Eigen::LLT<Eigen::MatrixXd>(ball.P).matrixL().transpose());
  *back = ball.euclidean() ? *lt : Eigen::MatrixXd(lt->inverse());
}

}  // namespace spherecover::internal
