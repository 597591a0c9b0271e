// Copyright 2026 The spherecover Authors.
/// \file
/// The nominal system (1) and the perturbed system (5) of the paper:
///   xdot = f(x, u) + g(x, u),  |g| <= mu  (6),
/// with f known and g unknown.
///
/// A System is type-erased so that the controller, the tubes and the OCP are
/// compiled once, in the library, for every user system. The user writes f
/// once as a template over the scalar type and wraps it with
/// MakeAutoDiffSystem (spherecover/mpc/autodiff.h), which instantiates it
/// with Ceres Jets to get exact Jacobians. Ceres stays out of this header:
/// only the translation unit that defines the system includes autodiff.h.
#ifndef SPHERECOVER_MPC_SYSTEM_H_
#define SPHERECOVER_MPC_SYSTEM_H_

#include <Eigen/Core>
#include <functional>
#include <string>

namespace spherecover::mpc {

/// A map R^in -> R^out with its Jacobian. eval(in, out, jac) writes out
/// (out_dim values) and, when jac is not null, the out_dim x in_dim Jacobian
/// in column-major order. It must be safe to call from several threads at
/// once (the controller solves the N policies of a horizon in parallel).
struct DifferentiableMap {
  int in_dim = 0;   ///< dimension of the argument, >= 0
  int out_dim = 0;  ///< dimension of the value, >= 1
  /// The map: writes out_dim values to out and, if jac is not null, the
  /// column-major out_dim x in_dim Jacobian; in holds in_dim values.
  std::function<void(const double* in, double* out, double* jac)> eval;

  /// The value at in. Throws InvalidArgumentError if in.size() != in_dim.
  Eigen::VectorXd Value(const Eigen::VectorXd& in) const;
  /// Returns the value and sets *jacobian (out_dim x in_dim). Throws
  /// InvalidArgumentError if in.size() != in_dim.
  Eigen::VectorXd Linearize(const Eigen::VectorXd& in, Eigen::MatrixXd* jacobian) const;
};

/// Box bounds on the input, lower <= u <= upper componentwise. Empty vectors
/// mean unbounded; an entry may be +-infinity.
struct InputBounds {
  Eigen::VectorXd lower;  ///< size m, or empty for no bounds
  Eigen::VectorXd upper;  ///< size m, or empty for no bounds
  /// True when bounds are given (lower is not empty).
  bool bounded() const { return lower.size() > 0; }
};

/// The nominal dynamics f of (1) with its dimensions, input bounds and the
/// uncertainty bound mu of (6) (Euclidean norm).
///
/// A value type; the map is shared between copies (std::function) and must
/// be safe to call concurrently.
class System {
 public:
  /// An empty system (state_dim() == 0), only to be assigned to.
  System() = default;
  /// `f` maps the concatenation (x, u) in R^(n+m) to xdot in R^n.
  /// Throws InvalidArgumentError (naming the field and value) when n < 1,
  /// m < 0, the map's dimensions disagree with n and m, mu is not finite or
  /// is negative, or the bounds have the wrong size or lower > upper.
  System(std::string name, int state_dim, int input_dim, DifferentiableMap f, double mu,
         InputBounds bounds = {});

  /// The arguments of the constructor: a name for reports, n, m, the
  /// uncertainty bound mu of (6) (|xdot - f(x, u)| <= mu, Euclidean), the
  /// input bounds and the map (x, u) -> f(x, u).
  ///@{
  const std::string& name() const { return name_; }
  int state_dim() const { return n_; }
  int input_dim() const { return m_; }
  double mu() const { return mu_; }
  const InputBounds& bounds() const { return bounds_; }
  const DifferentiableMap& map() const { return f_; }
  ///@}

  /// f(x, u).
  Eigen::VectorXd Evaluate(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const;
  /// f(x, u) with A = df/dx (n x n) and B = df/du (n x m).
  Eigen::VectorXd Linearize(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::MatrixXd* A,
                            Eigen::MatrixXd* B) const;
  /// u projected onto the input bounds.
  Eigen::VectorXd ClampInput(const Eigen::VectorXd& u) const;

 private:
  std::string name_;
  int n_ = 0;
  int m_ = 0;
  DifferentiableMap f_;
  double mu_ = 0.0;
  InputBounds bounds_;
};

/// The plant of the paper's Sec. V in n dimensions: the single integrator
/// xdot = u, state and input in R^n, unbounded input, with the uncertainty
/// bound mu of (6). f does not depend on x (df/dx = 0, df/du = I), so its
/// Lipschitz constant in x is 0; a controller's constant comes from the
/// closed loop (e.g. u = -K grad phi). Throws InvalidArgumentError unless
/// n >= 1 and mu is finite and >= 0.
System SingleIntegrator(int n, double mu, std::string name = "single integrator");

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_SYSTEM_H_
