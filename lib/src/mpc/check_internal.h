// Copyright 2026 The spherecover Authors.
// Argument checks shared by the mpc translation units: one message format,
// "<function>: <name> = <value> (<rule>)", thrown as InvalidArgumentError,
// and one way to print a state in a message.
#ifndef SPHERECOVER_MPC_CHECK_INTERNAL_H_
#define SPHERECOVER_MPC_CHECK_INTERNAL_H_

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>

#include "spherecover/core/error.h"

namespace spherecover::mpc::internal {

[[noreturn]] inline void Fail(const std::string& function, const std::string& what) {
  throw InvalidArgumentError(function + ": " + what);
}

inline void CheckFiniteNonNegative(const char* function, const char* name, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream os;
    os.precision(17);
    os << name << " = " << value << " (must be finite and >= 0)";
    Fail(function, os.str());
  }
}

// "(x0, x1, ...)" with `precision` significant digits, for messages that
// name a state.
inline std::string FormatPoint(const Eigen::VectorXd& x, int precision) {
  std::ostringstream os;
  os.precision(precision);
  os << '(';
  for (Eigen::Index i = 0; i < x.size(); ++i) os << (i ? ", " : "") << x[i];
  os << ')';
  return os.str();
}

}  // namespace spherecover::mpc::internal

#endif  // SPHERECOVER_MPC_CHECK_INTERNAL_H_
