// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/sphere_world.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mpc/sampling_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/mpc/autodiff.h"

namespace spherecover::mpc {
namespace {

std::string VectorString(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os.precision(17);
  os << "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << ")";
  return os.str();
}

std::string ShortVector(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os.precision(6);
  os << "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << ")";
  return os.str();
}

[[noreturn]] void FailSphereWorld(const std::string& what) {
  throw InvalidArgumentError("SphereWorld: " + what);
}

// phi, for Jets (NavigationFunctionMap).
struct PhiFunctor {
  SphereWorld world;
  double kappa;
  template <typename T>
  void operator()(const T* x, T* out) const {
    out[0] = NavigationFunction(world, kappa, x);
  }
};

// grad phi, for Jets (the Hessian; NavigationGradientMap).
struct GradientFunctor {
  SphereWorld world;
  double kappa;
  template <typename T>
  void operator()(const T* x, T* out) const {
    NavigationGradient(world, kappa, x, out);
  }
};

// u = -K grad phi (NavigationFeedbackLaw).
struct FeedbackFunctor {
  SphereWorld world;
  double kappa;
  double K;
  template <typename T>
  void operator()(const T* x, T* out) const {
    NavigationGradient(world, kappa, x, out);
    for (int k = 0; k < world.dim(); ++k) out[k] *= -K;
  }
};

}  // namespace

SphereWorld::SphereWorld(Eigen::VectorXd workspace_center, double workspace_radius,
                         std::vector<Sphere> obstacles, Eigen::VectorXd goal)
    : workspace_center_(std::move(workspace_center)),
      workspace_radius_(workspace_radius),
      obstacles_(std::move(obstacles)),
      goal_(std::move(goal)) {
  const Eigen::Index n = workspace_center_.size();
  std::ostringstream os;
  os.precision(17);
  if (n < 1) FailSphereWorld("workspace_center has size 0 (the dimension must be >= 1)");
  if (!workspace_center_.allFinite()) {
    FailSphereWorld("workspace_center = " + VectorString(workspace_center_) + " (must be finite)");
  }
  if (!std::isfinite(workspace_radius_) || workspace_radius_ <= 0.0) {
    os << "workspace_radius = " << workspace_radius_ << " (must be finite and > 0)";
    FailSphereWorld(os.str());
  }
  if (goal_.size() == 0) goal_ = Eigen::VectorXd::Zero(n);
  if (goal_.size() != n) {
    os << "goal has size " << goal_.size() << ", expected " << n;
    FailSphereWorld(os.str());
  }
  if (!goal_.allFinite()) FailSphereWorld("goal = " + VectorString(goal_) + " (must be finite)");
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const Sphere& o = obstacles_[i];
    if (o.center.size() != n) {
      os << "obstacles[" << i << "].center has size " << o.center.size() << ", expected " << n;
      FailSphereWorld(os.str());
    }
    if (!o.center.allFinite()) {
      os << "obstacles[" << i << "].center = " << VectorString(o.center) << " (must be finite)";
      FailSphereWorld(os.str());
    }
    if (!std::isfinite(o.radius) || o.radius <= 0.0) {
      os << "obstacles[" << i << "].radius = " << o.radius << " (must be finite and > 0)";
      FailSphereWorld(os.str());
    }
    const double reach = (o.center - workspace_center_).norm() + o.radius;
    if (!(reach < workspace_radius_)) {
      os << "obstacles[" << i << "] (center " << VectorString(o.center) << ", radius " << o.radius
         << ") is not inside the open workspace: |c - c_0| + r = " << reach
         << " >= workspace_radius = " << workspace_radius_;
      FailSphereWorld(os.str());
    }
    for (std::size_t j = 0; j < i; ++j) {
      const double d = (o.center - obstacles_[j].center).norm();
      if (!(d > o.radius + obstacles_[j].radius)) {
        os << "obstacles[" << j << "] and obstacles[" << i << "] intersect: centre distance " << d
           << " <= radii sum " << o.radius + obstacles_[j].radius;
        FailSphereWorld(os.str());
      }
    }
  }
  const WorldClearance c = Clearance(goal_);
  if (!(c.distance > 0.0)) {
    os << "goal = " << VectorString(goal_)
       << " is not in the interior of the free space (clearance " << c.distance << " to "
       << (c.nearest == WorldClearance::kWorkspaceBoundary
               ? std::string("the workspace boundary")
               : "obstacles[" + std::to_string(c.nearest) + "]")
       << ")";
    FailSphereWorld(os.str());
  }
}

SphereWorld SphereWorld::PaperExample() {
  return SphereWorld(Eigen::Vector2d(0.0, 0.0), 1.0, {Sphere{Eigen::Vector2d(0.2, 0.3), 0.1}},
                     Eigen::Vector2d(0.0, 0.0));
}

WorldClearance SphereWorld::Clearance(const Eigen::VectorXd& x) const {
  if (x.size() != dim()) {
    std::ostringstream os;
    os << "Clearance: x has size " << x.size() << ", expected " << dim();
    FailSphereWorld(os.str());
  }
  return Clearance(x.data());
}

WorldClearance SphereWorld::Clearance(const double* x) const {
  const Eigen::Map<const Eigen::VectorXd> p(x, dim());
  WorldClearance c;
  c.distance = workspace_radius_ - (p - workspace_center_).norm();
  c.nearest = WorldClearance::kWorkspaceBoundary;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const double d = (p - obstacles_[i].center).norm() - obstacles_[i].radius;
    if (d < c.distance) {
      c.distance = d;
      c.nearest = static_cast<int>(i);
    }
  }
  return c;
}

bool SphereWorld::IsAdmissible(const Eigen::VectorXd& x, double margin) const {
  return Clearance(x).distance >= margin;
}

std::vector<Eigen::VectorXd> SphereWorld::SampleAdmissible(int count, double margin,
                                                           std::uint64_t seed) const {
  std::ostringstream os;
  os.precision(17);
  if (count < 0) {
    os << "SampleAdmissible: count = " << count << " (must be >= 0)";
    FailSphereWorld(os.str());
  }
  if (std::isnan(margin) || margin < 0.0 || margin >= workspace_radius_) {
    os << "SampleAdmissible: margin = " << margin
       << " (must be in [0, workspace_radius = " << workspace_radius_ << "))";
    FailSphereWorld(os.str());
  }
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<std::size_t>(count));
  const std::int64_t budget = 1000 * static_cast<std::int64_t>(count) + 1000000;
  for (std::int64_t draw = 0; draw < budget && static_cast<int>(out.size()) < count; ++draw) {
    Eigen::VectorXd x =
        workspace_center_ + workspace_radius_ * internal::UniformInUnitBall(dim(), rng);
    if (Clearance(x.data()).distance >= margin) out.push_back(std::move(x));
  }
  if (static_cast<int>(out.size()) < count) {
    os << "SampleAdmissible: margin = " << margin << " accepted only " << out.size() << " of "
       << count << " points in " << budget << " draws (the admissible region is too thin)";
    FailSphereWorld(os.str());
  }
  return out;
}

std::string SphereWorld::BriefReport() const {
  std::ostringstream os;
  os << "sphere world: n = " << dim() << ", workspace B(" << ShortVector(workspace_center_) << ", "
     << workspace_radius_ << "), " << obstacles_.size()
     << (obstacles_.size() == 1 ? " obstacle" : " obstacles") << ", goal " << ShortVector(goal_);
  return os.str();
}

void ValidateKappa(double kappa) {
  if (!std::isfinite(kappa) || kappa < 1.0) {
    std::ostringstream os;
    os.precision(17);
    os << "navigation function: kappa = " << kappa << " (must be finite and >= 1)";
    throw InvalidArgumentError(os.str());
  }
}

DifferentiableMap NavigationFunctionMap(const SphereWorld& w, double kappa) {
  ValidateKappa(kappa);
  return MakeDynamicAutoDiffMap(PhiFunctor{w, kappa}, w.dim(), 1);
}

DifferentiableMap NavigationGradientMap(const SphereWorld& w, double kappa) {
  ValidateKappa(kappa);
  return MakeDynamicAutoDiffMap(GradientFunctor{w, kappa}, w.dim(), w.dim());
}

DifferentiableMap NavigationFeedbackLaw(const SphereWorld& w, double kappa, double K) {
  ValidateKappa(kappa);
  if (!std::isfinite(K) || K <= 0.0) {
    std::ostringstream os;
    os.precision(17);
    os << "NavigationFeedbackLaw: K = " << K << " (must be finite and > 0)";
    throw InvalidArgumentError(os.str());
  }
  return MakeDynamicAutoDiffMap(FeedbackFunctor{w, kappa, K}, w.dim(), w.dim());
}

DifferentiableMap ClearancePenaltyResidual(const SphereWorld& w, double ring, double weight) {
  if (!std::isfinite(ring) || !(ring > 0.0) || !std::isfinite(weight) || !(weight > 0.0)) {
    std::ostringstream os;
    os << "ClearancePenaltyResidual: ring = " << ring << ", weight = " << weight
       << " (both must be finite and > 0)";
    throw InvalidArgumentError(os.str());
  }
  const int n = w.dim();
  const int p = static_cast<int>(w.obstacles().size()) + 1;
  DifferentiableMap r;
  r.in_dim = n;
  r.out_dim = p;
  r.eval = [w, ring, s = std::sqrt(weight), n, p](const double* x, double* out, double* jac) {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    if (jac) Eigen::Map<Eigen::MatrixXd>(jac, p, n).setZero();
    for (int i = 0; i < p; ++i) {
      const Eigen::VectorXd dx =
          i == 0 ? Eigen::VectorXd(xv - w.workspace_center())
                 : Eigen::VectorXd(xv - w.obstacles()[static_cast<std::size_t>(i - 1)].center);
      const double norm = dx.norm();
      // The clearance d_i and the sign of its gradient along dx / |dx|.
      const double d = i == 0 ? w.workspace_radius() - norm
                              : norm - w.obstacles()[static_cast<std::size_t>(i - 1)].radius;
      const double sign = i == 0 ? -1.0 : 1.0;
      const double h = ring - d;
      out[i] = h > 0.0 ? s * h : 0.0;
      if (jac && h > 0.0 && norm > 0.0) {
        // d r_i / dx = -s grad d_i = -s sign dx' / |dx|.
        for (int k = 0; k < n; ++k)
          jac[i + static_cast<std::ptrdiff_t>(k) * p] = -s * sign * dx[k] / norm;
      }
    }
  };
  return r;
}

}  // namespace spherecover::mpc
