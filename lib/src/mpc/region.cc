// Copyright 2026 The spherecover Authors.
#include "spherecover/mpc/region.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mpc/check_internal.h"
#include "mpc/sampling_internal.h"
#include "spherecover/core/error.h"

namespace spherecover::mpc {
namespace {

[[noreturn]] void FailRegion(const std::string& what) { throw InvalidArgumentError(what); }

void CheckRadius(const char* function, double radius) {
  if (!std::isfinite(radius) || radius <= 0.0) {
    std::ostringstream os;
    os.precision(17);
    os << function << ": radius = " << radius << " (must be finite and > 0)";
    FailRegion(os.str());
  }
}

void CheckVector(const char* function, const char* name, const Eigen::VectorXd& v) {
  if (v.size() == 0)
    FailRegion(std::string(function) + ": " + name + " is empty (the dimension must be >= 1)");
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      std::ostringstream os;
      os.precision(17);
      os << function << ": " << name << "[" << i << "] = " << v[i] << " (must be finite)";
      FailRegion(os.str());
    }
  }
}

// The point of the segment [p, q] nearest to x.
Eigen::VectorXd NearestOnSegment(const Eigen::VectorXd& p, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& x) {
  const Eigen::VectorXd d = q - p;
  const double dd = d.squaredNorm();
  if (!(dd > 0.0)) return p;
  const double t = std::clamp((x - p).dot(d) / dd, 0.0, 1.0);
  return p + t * d;
}

}  // namespace

const char* ToString(Region::Kind kind) {
  switch (kind) {
    case Region::Kind::kBall:
      return "ball";
    case Region::Kind::kBox:
      return "box";
    case Region::Kind::kTube:
      return "tube";
    case Region::Kind::kWorld:
      return "world";
  }
  return "?";
}

Region Region::Ball(Eigen::VectorXd center, double radius) {
  CheckVector("Region::Ball", "center", center);
  CheckRadius("Region::Ball", radius);
  Region r;
  r.kind_ = Kind::kBall;
  r.dim_ = static_cast<int>(center.size());
  r.a_ = std::move(center);
  r.radius_ = radius;
  return r;
}

Region Region::Box(Eigen::VectorXd lower, Eigen::VectorXd upper) {
  CheckVector("Region::Box", "lower", lower);
  CheckVector("Region::Box", "upper", upper);
  if (lower.size() != upper.size()) {
    std::ostringstream os;
    os << "Region::Box: lower has " << lower.size() << " entries but upper has " << upper.size();
    FailRegion(os.str());
  }
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (!(lower[i] < upper[i])) {
      std::ostringstream os;
      os.precision(17);
      os << "Region::Box: lower[" << i << "] = " << lower[i] << " must be < upper[" << i
         << "] = " << upper[i];
      FailRegion(os.str());
    }
  }
  Region r;
  r.kind_ = Kind::kBox;
  r.dim_ = static_cast<int>(lower.size());
  r.a_ = std::move(lower);
  r.b_ = std::move(upper);
  return r;
}

Region Region::Tube(Eigen::MatrixXd points, double radius) {
  if (points.rows() == 0 || points.cols() == 0) {
    std::ostringstream os;
    os << "Region::Tube: points is " << points.rows() << " x " << points.cols()
       << " (need dim >= 1 rows and at least one point)";
    FailRegion(os.str());
  }
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      if (!std::isfinite(points(i, j))) {
        std::ostringstream os;
        os.precision(17);
        os << "Region::Tube: points(" << i << ", " << j << ") = " << points(i, j)
           << " (must be finite)";
        FailRegion(os.str());
      }
    }
  }
  CheckRadius("Region::Tube", radius);
  Region r;
  r.kind_ = Kind::kTube;
  r.dim_ = static_cast<int>(points.rows());
  r.radius_ = radius;
  r.points_ = std::move(points);
  return r;
}

Region Region::Admissible(const SphereWorld& world, double margin) {
  if (std::isnan(margin) || margin < 0.0 || margin >= world.workspace_radius()) {
    std::ostringstream os;
    os.precision(17);
    os << "Region::Admissible: margin = " << margin
       << " (must be in [0, workspace_radius = " << world.workspace_radius() << "))";
    FailRegion(os.str());
  }
  Region r;
  r.kind_ = Kind::kWorld;
  r.dim_ = world.dim();
  r.world_ = world;
  r.margin_ = margin;
  return r;
}

void Region::CheckDim(const Eigen::VectorXd& x, const char* function) const {
  if (x.size() != dim()) {
    std::ostringstream os;
    os << "Region::" << function << ": x has " << x.size() << " entries, but the "
       << ToString(kind_) << " has dimension " << dim();
    FailRegion(os.str());
  }
}

double Region::PolylineDistance(const Eigen::VectorXd& x) const {
  double d = (x - points_.col(0)).norm();
  for (Eigen::Index j = 0; j + 1 < points_.cols(); ++j) {
    d = std::min(d, (x - NearestOnSegment(points_.col(j), points_.col(j + 1), x)).norm());
  }
  return d;
}

double Region::Excess(const Eigen::VectorXd& x) const {
  CheckDim(x, "Excess");
  if (!x.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  switch (kind_) {
    case Kind::kBall:
      return std::max(0.0, (x - a_).norm() - radius_);
    case Kind::kBox:
      return (x - x.cwiseMax(a_).cwiseMin(b_)).norm();
    case Kind::kTube:
      return std::max(0.0, PolylineDistance(x) - radius_);
    case Kind::kWorld:
      return std::max(0.0, margin_ - world_->Clearance(x).distance);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double Region::Depth(const Eigen::VectorXd& x) const {
  CheckDim(x, "Depth");
  if (!x.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  switch (kind_) {
    case Kind::kBall:
      return radius_ - (x - a_).norm();
    case Kind::kBox:
      return std::min((x - a_).minCoeff(), (b_ - x).minCoeff());
    case Kind::kTube:
      return radius_ - PolylineDistance(x);
    case Kind::kWorld:
      return world_->Clearance(x).distance - margin_;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

Eigen::VectorXd Region::Project(const Eigen::VectorXd& x) const {
  CheckDim(x, "Project");
  switch (kind_) {
    case Kind::kBall: {
      const Eigen::VectorXd d = x - a_;
      const double r = d.norm();
      return r <= radius_ ? x : Eigen::VectorXd(a_ + d * (radius_ / r));
    }
    case Kind::kBox:
      return x.cwiseMax(a_).cwiseMin(b_);
    case Kind::kTube: {
      Eigen::VectorXd best = points_.col(0);
      double best_d = (x - best).norm();
      for (Eigen::Index j = 0; j + 1 < points_.cols(); ++j) {
        Eigen::VectorXd p = NearestOnSegment(points_.col(j), points_.col(j + 1), x);
        const double d = (x - p).norm();
        if (d < best_d) {
          best_d = d;
          best = std::move(p);
        }
      }
      return best_d <= radius_ ? x : Eigen::VectorXd(best + (x - best) * (radius_ / best_d));
    }
    case Kind::kWorld: {
      // Radial pushes (a few rounds, since pushing out of one inflated
      // obstacle can move the point towards the workspace boundary); the
      // factors 1 -+ 1e-12 land strictly inside despite rounding.
      const int n = dim();
      const SphereWorld& world = *world_;
      Eigen::VectorXd z = x;
      const Eigen::VectorXd& c0 = world.workspace_center();
      const double inner = (world.workspace_radius() - margin_) * (1.0 - 1e-12);
      for (int round = 0; round < 8; ++round) {
        bool moved = false;
        const Eigen::VectorXd d = z - c0;
        const double r = d.norm();
        if (r > inner) {
          z = c0 + d * (inner / r);
          moved = true;
        }
        for (const Sphere& o : world.obstacles()) {
          const double outer = (o.radius + margin_) * (1.0 + 1e-12);
          Eigen::VectorXd e = z - o.center;
          double q = e.norm();
          if (q < outer) {
            if (q == 0.0) {
              e = Eigen::VectorXd::Unit(n, 0);
              q = 1.0;
            }
            z = o.center + e * (outer / q);
            moved = true;
          }
        }
        if (!moved) break;
      }
      return z;
    }
  }
  return x;
}

std::vector<Eigen::VectorXd> Region::Sample(int count, std::uint64_t seed) const {
  if (count < 0) {
    FailRegion("Region::Sample: count = " + std::to_string(count) + " (must be >= 0)");
  }
  if (kind_ == Kind::kWorld) return world_->SampleAdmissible(count, margin_, seed);
  const int n = dim();
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<std::size_t>(count));
  // A tube's polyline by arc length: the cumulative lengths of its segments.
  std::vector<double> cumulative;
  if (kind_ == Kind::kTube) {
    cumulative.push_back(0.0);
    for (Eigen::Index j = 0; j + 1 < points_.cols(); ++j) {
      cumulative.push_back(cumulative.back() + (points_.col(j + 1) - points_.col(j)).norm());
    }
  }
  for (int s = 0; s < count; ++s) {
    Eigen::VectorXd x(n);
    switch (kind_) {
      case Kind::kBall:
        x = a_ + radius_ * internal::UniformInUnitBall(n, rng);
        break;
      case Kind::kBox:
        for (int i = 0; i < n; ++i) x[i] = a_[i] + (b_[i] - a_[i]) * internal::Uniform01(rng);
        // 1 - 2^-53 times the width can round up to upper; keep it inside.
        x = x.cwiseMin(b_);
        break;
      case Kind::kTube: {
        const double total = cumulative.back();
        Eigen::VectorXd p = points_.col(0);
        if (total > 0.0) {
          const double at = total * internal::Uniform01(rng);
          const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), at);
          const Eigen::Index j = std::min<Eigen::Index>(
              static_cast<Eigen::Index>(it - cumulative.begin()) - 1, points_.cols() - 2);
          const double length =
              cumulative[static_cast<std::size_t>(j) + 1] - cumulative[static_cast<std::size_t>(j)];
          const double t =
              length > 0.0 ? (at - cumulative[static_cast<std::size_t>(j)]) / length : 0.0;
          p = points_.col(j) + std::clamp(t, 0.0, 1.0) * (points_.col(j + 1) - points_.col(j));
        }
        x = p + radius_ * internal::UniformInUnitBall(n, rng);
        break;
      }
      case Kind::kWorld:
        break;
    }
    out.push_back(std::move(x));
  }
  return out;
}

double Region::Scale() const {
  switch (kind_) {
    case Kind::kBall:
      return radius_;
    case Kind::kBox:
      return 0.5 * (b_ - a_).maxCoeff();
    case Kind::kTube: {
      const Eigen::VectorXd extent = points_.rowwise().maxCoeff() - points_.rowwise().minCoeff();
      return radius_ + 0.5 * extent.maxCoeff();
    }
    case Kind::kWorld:
      return world_->workspace_radius();
  }
  return 1.0;
}

std::string Region::Describe() const {
  std::ostringstream os;
  os.precision(6);
  switch (kind_) {
    case Kind::kBall:
      os << "ball B(" << internal::FormatPoint(a_, 6) << ", " << radius_ << ")";
      break;
    case Kind::kBox:
      os << "box [" << internal::FormatPoint(a_, 6) << ", " << internal::FormatPoint(b_, 6) << "]";
      break;
    case Kind::kTube:
      os << "tube of radius " << radius_ << " around " << points_.cols() << " point"
         << (points_.cols() == 1 ? "" : "s") << " from " << internal::FormatPoint(points_.col(0), 6)
         << " to " << internal::FormatPoint(points_.col(points_.cols() - 1), 6);
      break;
    case Kind::kWorld: {
      const SphereWorld& w = *world_;
      os << "the points at clearance >= " << margin_ << " of the world (workspace ball of radius "
         << w.workspace_radius() << " at " << internal::FormatPoint(w.workspace_center(), 6) << ", "
         << w.obstacles().size() << " obstacle" << (w.obstacles().size() == 1 ? "" : "s") << ")";
      break;
    }
  }
  return os.str();
}

}  // namespace spherecover::mpc
