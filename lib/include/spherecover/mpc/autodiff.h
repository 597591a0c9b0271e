// Copyright 2026 The spherecover Authors.
/// \file
/// Exact Jacobians for user-written dynamics, by forward-mode automatic
/// differentiation with Ceres Jets (ceres/jet.h, header-only).
///
/// This is the one public header that includes a Ceres header. Include it
/// only in the translation unit that defines your system; everything else
/// (the controller, tubes, OCP) sees the type-erased System of system.h.
///
/// A functor for a map is any object with
///   `template <typename T> void operator()(const T* in, T* out) const;`
/// and a functor for a system is any object with
///   `template <typename T> void operator()(const T* x, const T* u, T* xdot) const;`
/// written once for every scalar type T (double and ceres::Jet). It must be
/// safe to call concurrently.
#ifndef SPHERECOVER_MPC_AUTODIFF_H_
#define SPHERECOVER_MPC_AUTODIFF_H_

#include <ceres/jet.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "spherecover/mpc/system.h"

namespace spherecover::mpc {

namespace internal {

/// Evaluates functor at `in` with Jets seeded for the inputs
/// [begin, begin + kStride) and copies those derivative columns into jac.
template <int kStride, typename Functor>
void JetColumns(const Functor& functor, int in_dim, int out_dim, const double* in, double* out,
                double* jac, int begin) {
  using J = ceres::Jet<double, kStride>;
  std::vector<J> jin(static_cast<std::size_t>(in_dim));
  std::vector<J> jout(static_cast<std::size_t>(out_dim));
  for (int i = 0; i < in_dim; ++i) {
    jin[static_cast<std::size_t>(i)] = J(in[i]);
    if (i >= begin && i < begin + kStride) jin[static_cast<std::size_t>(i)].v[i - begin] = 1.0;
  }
  functor(jin.data(), jout.data());
  const int end = std::min(in_dim, begin + kStride);
  for (int j = 0; j < out_dim; ++j) {
    out[j] = jout[static_cast<std::size_t>(j)].a;
    for (int i = begin; i < end; ++i)
      jac[static_cast<std::size_t>(i) * static_cast<std::size_t>(out_dim) +
          static_cast<std::size_t>(j)] = jout[static_cast<std::size_t>(j)].v[i - begin];
  }
}

template <typename Functor>
struct SystemAsMap {
  Functor f;
  int n;
  template <typename T>
  void operator()(const T* xu, T* xdot) const {
    f(xu, xu + n, xdot);
  }
};

}  // namespace internal

/// A map of fixed dimensions, differentiated in one pass with
/// ceres::Jet<double, kIn>. Fastest for small systems.
template <int kIn, int kOut, typename Functor>
DifferentiableMap MakeFixedAutoDiffMap(Functor functor) {
  static_assert(kIn >= 1 && kOut >= 1, "dimensions must be positive");
  DifferentiableMap map;
  map.in_dim = kIn;
  map.out_dim = kOut;
  map.eval = [functor](const double* in, double* out, double* jac) {
    if (jac == nullptr) {
      functor(in, out);
      return;
    }
    internal::JetColumns<kIn>(functor, kIn, kOut, in, out, jac, 0);
  };
  return map;
}

/// A map whose dimensions are known only at run time, differentiated in
/// chunks of kStride input directions (as ceres::DynamicAutoDiffCostFunction
/// does), so any dimension works with one Jet type.
template <typename Functor, int kStride = 8>
DifferentiableMap MakeDynamicAutoDiffMap(Functor functor, int in_dim, int out_dim) {
  DifferentiableMap map;
  map.in_dim = in_dim;
  map.out_dim = out_dim;
  map.eval = [functor, in_dim, out_dim](const double* in, double* out, double* jac) {
    if (jac == nullptr) {
      functor(in, out);
      return;
    }
    for (int begin = 0; begin < in_dim; begin += kStride)
      internal::JetColumns<kStride>(functor, in_dim, out_dim, in, out, jac, begin);
  };
  return map;
}

/// A System from a functor f(x, u, xdot), dimensions fixed at compile time.
template <int kN, int kM, typename Functor>
System MakeFixedAutoDiffSystem(std::string name, Functor functor, double mu,
                               InputBounds bounds = {}) {
  return System(std::move(name), kN, kM,
                MakeFixedAutoDiffMap<kN + kM, kN>(internal::SystemAsMap<Functor>{functor, kN}), mu,
                std::move(bounds));
}

/// A System from a functor f(x, u, xdot), dimensions given at run time.
template <typename Functor>
System MakeAutoDiffSystem(std::string name, int state_dim, int input_dim, Functor functor,
                          double mu, InputBounds bounds = {}) {
  return System(std::move(name), state_dim, input_dim,
                MakeDynamicAutoDiffMap(internal::SystemAsMap<Functor>{functor, state_dim},
                                       state_dim + input_dim, state_dim),
                mu, std::move(bounds));
}

}  // namespace spherecover::mpc

#endif  // SPHERECOVER_MPC_AUTODIFF_H_
