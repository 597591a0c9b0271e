// Copyright 2026 The spherecover Authors.
// Small systems and maps shared by the tests of tests/mpc (and the MPC
// benchmarks of apps/bench): the planar single integrator of the paper's
// Sec. V, V = |x|^2 and a cart-pole.
#ifndef SPHERECOVER_TESTS_MPC_TEST_MAPS_H_
#define SPHERECOVER_TESTS_MPC_TEST_MAPS_H_

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "spherecover/mpc/autodiff.h"
#include "spherecover/mpc/system.h"

namespace spherecover::mpc::test_maps {

/// xdot = u in R^2.
struct SingleIntegrator2 {
  template <typename T>
  void operator()(const T* /*x*/, const T* u, T* xdot) const {
    xdot[0] = u[0];
    xdot[1] = u[1];
  }
};

/// Two double integrators: (p1, v1, p2, v2)' = (v1, u1, v2, u2).
struct DoubleIntegrators {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    xdot[0] = x[1];
    xdot[1] = u[0];
    xdot[2] = x[3];
    xdot[3] = u[1];
  }
};

/// The two double integrators with |u_j| <= bound (none when infinite).
inline System DoubleIntegratorsSystem(double mu,
                                      double bound = std::numeric_limits<double>::infinity()) {
  InputBounds b;
  if (std::isfinite(bound)) {
    b.lower = Eigen::VectorXd::Constant(2, -bound);
    b.upper = Eigen::VectorXd::Constant(2, bound);
  }
  return MakeFixedAutoDiffSystem<4, 2>("double integrators", DoubleIntegrators{}, mu, b);
}

/// V = |x|_P^2 for a diagonal P as the residual diag(sqrt(P)) x
/// (OcpOptions::terminal_residual).
inline DifferentiableMap DiagonalRootResidual(const Eigen::VectorXd& weights) {
  DifferentiableMap map;
  map.in_dim = static_cast<int>(weights.size());
  map.out_dim = map.in_dim;
  map.eval = [root = Eigen::VectorXd(weights.cwiseSqrt())](const double* x, double* out,
                                                           double* jac) {
    const Eigen::Index n = root.size();
    Eigen::Map<Eigen::VectorXd>(out, n) =
        root.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x, n));
    if (jac) Eigen::Map<Eigen::MatrixXd>(jac, n, n) = root.asDiagonal();
  };
  return map;
}

/// The cart-pole of Barto, Sutton & Anderson (1983), with the pole angle
/// measured from upright: cart mass 1, pole mass 0.1, half-length 0.5,
/// g = 9.81; state (position, angle, velocity, angular velocity), input the
/// force on the cart.
struct CartPole {
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    using std::cos;
    using std::sin;
    const double mc = 1.0, mp = 0.1, l = 0.5, g = 9.81;
    const T s = sin(x[1]), c = cos(x[1]);
    const T tmp = (u[0] + mp * l * x[3] * x[3] * s) / (mc + mp);
    const T alpha = (g * s - c * tmp) / (l * (4.0 / 3.0 - mp * c * c / (mc + mp)));
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = tmp - mp * l * alpha * c / (mc + mp);
    xdot[3] = alpha;
  }
};

/// The cart-pole with mu = 0.1 and no input bounds.
inline System CartPoleSystem() {
  return MakeFixedAutoDiffSystem<4, 1>("cart-pole", CartPole{}, 0.1);
}

/// xdot = u with |u_j| <= bound and mu = 0.1 (the paper's Sec. V plant for
/// bound 1).
inline System BoxedIntegrator(double bound = 1.0) {
  InputBounds b;
  b.lower = Eigen::VectorXd::Constant(2, -bound);
  b.upper = Eigen::VectorXd::Constant(2, bound);
  return MakeFixedAutoDiffSystem<2, 2>("single integrator", SingleIntegrator2{}, 0.1, b);
}

/// xdot = a x + u in R^N: with ScalarGain, the closed loop (a - k) x, whose
/// L = |a - k| and one-sided l = a - k are known exactly.
template <int N>
struct ScalarLinear {
  double a;
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    for (int i = 0; i < N; ++i) xdot[i] = a * x[i] + u[i];
  }
};

/// u = -k x in R^N.
template <int N>
struct ScalarGain {
  double k;
  template <typename T>
  void operator()(const T* x, T* u) const {
    for (int i = 0; i < N; ++i) u[i] = -k * x[i];
  }
};

/// V(x) = |x|^2 on R^2, with its gradient as the Jacobian.
inline DifferentiableMap SquaredNorm() {
  DifferentiableMap V;
  V.in_dim = 2;
  V.out_dim = 1;
  V.eval = [](const double* x, double* out, double* jac) {
    out[0] = x[0] * x[0] + x[1] * x[1];
    if (jac) {
      jac[0] = 2 * x[0];
      jac[1] = 2 * x[1];
    }
  };
  return V;
}

}  // namespace spherecover::mpc::test_maps

#endif  // SPHERECOVER_TESTS_MPC_TEST_MAPS_H_
