// Copyright 2026 The spherecover Authors.
#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>

#include "spherecover/core/error.h"
#include "spherecover/cover/ball_cover.h"

namespace spherecover {

void Ball::Validate() const {
  if (center.size() < 1) throw InvalidArgumentError("ball: center is empty (dimension 0)");
  for (int i = 0; i < center.size(); ++i) {
    if (!std::isfinite(center[i])) {
      std::ostringstream os;
      os << "ball: center[" << i << "] = " << center[i] << " is not finite";
      throw InvalidArgumentError(os.str());
    }
  }
  if (!std::isfinite(radius) || !(radius > 0)) {
    std::ostringstream os;
    os << "ball: radius = " << radius << " must be finite and > 0";
    throw InvalidArgumentError(os.str());
  }
  if (P.size() == 0) return;
  if (P.rows() != dim() || P.cols() != dim()) {
    std::ostringstream os;
    os << "ball: P is " << P.rows() << "x" << P.cols() << ", expected " << dim() << "x" << dim();
    throw InvalidArgumentError(os.str());
  }
  if (!P.allFinite()) throw InvalidArgumentError("ball: P has a non-finite entry");
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-12 * P.cwiseAbs().maxCoeff()) {
    throw InvalidArgumentError("ball: P is not symmetric");
  }
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) throw InvalidArgumentError("ball: P is not positive definite");
}

const char* ToString(CertificateKind kind) {
  switch (kind) {
    case CertificateKind::kNone:
      return "none";
    case CertificateKind::kLattice:
      return "lattice";
    case CertificateKind::kExact:
      return "exact";
    case CertificateKind::kEmpirical:
      return "empirical";
    case CertificateKind::kShell:
      return "shell";
  }
  return "?";
}

}  // namespace spherecover
