// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/system.h"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "spherecover/core/error.h"

namespace spherecover::mpc {
namespace {

[[noreturn]] void FailSystem(const std::string& what) {
  throw InvalidArgumentError("system: " + what);
}

}  // namespace

Eigen::VectorXd DifferentiableMap::Value(const Eigen::VectorXd& in) const {
  if (in.size() != in_dim) {
    std::ostringstream os;
    os << "map: input has size " << in.size() << ", expected " << in_dim;
    throw InvalidArgumentError(os.str());
  }
  Eigen::VectorXd out(out_dim);
  eval(in.data(), out.data(), nullptr);
  return out;
}

Eigen::VectorXd DifferentiableMap::Linearize(const Eigen::VectorXd& in,
                                             Eigen::MatrixXd* jacobian) const {
  if (in.size() != in_dim) {
    std::ostringstream os;
    os << "map: input has size " << in.size() << ", expected " << in_dim;
    throw InvalidArgumentError(os.str());
  }
  Eigen::VectorXd out(out_dim);
  jacobian->resize(out_dim, in_dim);
  eval(in.data(), out.data(), jacobian->data());
  return out;
}

System::System(std::string name, int state_dim, int input_dim, DifferentiableMap f, double mu,
               InputBounds bounds)
    : name_(std::move(name)),
      n_(state_dim),
      m_(input_dim),
      f_(std::move(f)),
      mu_(mu),
      bounds_(std::move(bounds)) {
  std::ostringstream os;
  if (n_ < 1) {
    os << "state_dim = " << n_ << " (must be >= 1)";
    FailSystem(os.str());
  }
  if (m_ < 0) {
    os << "input_dim = " << m_ << " (must be >= 0)";
    FailSystem(os.str());
  }
  if (!f_.eval) FailSystem("f is empty");
  if (f_.in_dim != n_ + m_ || f_.out_dim != n_) {
    os << "f maps R^" << f_.in_dim << " -> R^" << f_.out_dim << ", expected R^" << n_ + m_
       << " -> R^" << n_;
    FailSystem(os.str());
  }
  if (!std::isfinite(mu_) || mu_ < 0) {
    os << "mu = " << mu_ << " (must be finite and >= 0)";
    FailSystem(os.str());
  }
  if (bounds_.lower.size() != bounds_.upper.size() ||
      (bounds_.bounded() && bounds_.lower.size() != m_)) {
    os << "input bounds have sizes " << bounds_.lower.size() << " and " << bounds_.upper.size()
       << ", expected " << m_;
    FailSystem(os.str());
  }
  for (Eigen::Index i = 0; i < bounds_.lower.size(); ++i) {
    if (std::isnan(bounds_.lower[i]) || std::isnan(bounds_.upper[i]) ||
        bounds_.lower[i] > bounds_.upper[i]) {
      os << "input bound " << i << ": lower = " << bounds_.lower[i]
         << ", upper = " << bounds_.upper[i];
      FailSystem(os.str());
    }
  }
}

Eigen::VectorXd System::Evaluate(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const {
  if (x.size() != n_ || u.size() != m_) {
    std::ostringstream os;
    os << "Evaluate: x has size " << x.size() << " and u " << u.size() << ", expected " << n_
       << " and " << m_;
    FailSystem(os.str());
  }
  Eigen::VectorXd xu(n_ + m_);
  xu << x, u;
  Eigen::VectorXd xdot(n_);
  f_.eval(xu.data(), xdot.data(), nullptr);
  return xdot;
}

Eigen::VectorXd System::Linearize(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                  Eigen::MatrixXd* A, Eigen::MatrixXd* B) const {
  if (x.size() != n_ || u.size() != m_) {
    std::ostringstream os;
    os << "Linearize: x has size " << x.size() << " and u " << u.size() << ", expected " << n_
       << " and " << m_;
    FailSystem(os.str());
  }
  Eigen::VectorXd xu(n_ + m_);
  xu << x, u;
  Eigen::VectorXd xdot(n_);
  Eigen::MatrixXd jac(n_, n_ + m_);
  f_.eval(xu.data(), xdot.data(), jac.data());
  *A = jac.leftCols(n_);
  *B = jac.rightCols(m_);
  return xdot;
}

Eigen::VectorXd System::ClampInput(const Eigen::VectorXd& u) const {
  if (!bounds_.bounded()) return u;
  return u.cwiseMax(bounds_.lower).cwiseMin(bounds_.upper);
}

System SingleIntegrator(int n, double mu, std::string name) {
  if (n < 1)
    throw InvalidArgumentError("SingleIntegrator: n = " + std::to_string(n) + " must be >= 1");
  DifferentiableMap f;
  f.in_dim = 2 * n;
  f.out_dim = n;
  f.eval = [n](const double* xu, double* out, double* jac) {
    for (int i = 0; i < n; ++i) out[i] = xu[n + i];
    if (jac == nullptr) return;
    // Column-major out_dim x in_dim: zero df/dx, identity df/du.
    for (int k = 0; k < n * 2 * n; ++k) jac[k] = 0.0;
    for (int i = 0; i < n; ++i) jac[(n + i) * n + i] = 1.0;
  };
  // The constructor checks mu (finite, >= 0) and names it.
  return System(std::move(name), n, n, std::move(f), mu);
}

}  // namespace spherecover::mpc
