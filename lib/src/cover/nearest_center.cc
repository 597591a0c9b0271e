// Copyright 2026 The spherecover Authors.
#include "spherecover/cover/nearest_center.h"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "spherecover/core/error.h"

namespace spherecover {

std::size_t NearestCenterIndex::KeyHash::operator()(const std::vector<long long>& k) const {
  std::size_t h = 1469598103934665603ull;
  for (long long v : k) h = (h ^ static_cast<std::size_t>(v)) * 1099511628211ull;
  return h;
}

NearestCenterIndex::NearestCenterIndex(BallCover cover, const Lattice* lattice)
    : cover_(std::move(cover)) {
  if (cover_.count() < 1) throw InvalidArgumentError("nearest centre: the cover has no centres");
  const int n = cover_.ball.dim();
  if (cover_.centers.rows() != n) {
    std::ostringstream os;
    os << "nearest centre: centres have dimension " << cover_.centers.rows() << ", ball " << n;
    throw InvalidArgumentError(os.str());
  }
  if (!cover_.frame.valid() || lattice == nullptr) return;
  if (lattice->dim() != n) {
    std::ostringstream os;
    os << "nearest centre: lattice " << lattice->name() << " has dimension " << lattice->dim()
       << ", cover " << n;
    throw InvalidArgumentError(os.str());
  }
  basis_ = lattice->basis();
  basis_inv_ = basis_.inverse();
  back_inv_ = cover_.frame.back.inverse();
  // Integer coordinates of every centre, to map a decoded point to its
  // column. A centre whose coordinates are not integral within 1e-6 means
  // the lattice is not the cover's: fall back to scanning.
  for (int j = 0; j < cover_.count(); ++j) {
    const Eigen::VectorXd y = back_inv_ * (cover_.centers.col(j) - cover_.ball.center);
    const Eigen::VectorXd k = basis_inv_ * (y / cover_.frame.scale) + cover_.frame.offset;
    std::vector<long long> key(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const double r = std::round(k[i]);
      if (std::abs(k[i] - r) > 1e-6) {
        by_key_.clear();
        return;
      }
      key[static_cast<std::size_t>(i)] = static_cast<long long>(r);
    }
    by_key_.emplace(std::move(key), j);
  }
  decoder_ = MakeDecoder(*lattice);
}

double NearestCenterIndex::Distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  const Eigen::VectorXd d = a - b;
  return cover_.ball.euclidean() ? d.norm() : std::sqrt(d.dot(cover_.ball.P * d));
}

NearestCenterResult NearestCenterIndex::Scan(const Eigen::VectorXd& x) const {
  NearestCenterResult best;
  best.distance = std::numeric_limits<double>::infinity();
  for (int j = 0; j < cover_.count(); ++j) {
    const double d = Distance(x, cover_.centers.col(j));
    if (d < best.distance) {
      best.distance = d;
      best.index = j;
    }
  }
  return best;
}

NearestCenterResult NearestCenterIndex::Nearest(const Eigen::VectorXd& x) const {
  if (x.size() != cover_.ball.dim() || !x.allFinite()) {
    std::ostringstream os;
    os << "nearest centre: query has size " << x.size() << " (expected " << cover_.ball.dim()
       << ") or is not finite";
    throw InvalidArgumentError(os.str());
  }
  if (decoder_) {
    const Eigen::VectorXd y = back_inv_ * (x - cover_.ball.center);
    const Eigen::VectorXd z = y / cover_.frame.scale + basis_ * cover_.frame.offset;
    const Eigen::VectorXd p = decoder_->Closest(z);
    const Eigen::VectorXd k = basis_inv_ * p;
    std::vector<long long> key(static_cast<std::size_t>(k.size()));
    for (Eigen::Index i = 0; i < k.size(); ++i)
      key[static_cast<std::size_t>(i)] = std::llround(k[i]);
    auto it = by_key_.find(key);
    if (it != by_key_.end()) {
      NearestCenterResult r;
      r.index = it->second;
      r.distance = Distance(x, cover_.centers.col(it->second));
      r.decoded = true;
      return r;
    }
    // The nearest lattice point is not in the cover: x is outside the
    // covered ball. Scan, so the caller still gets the nearest centre.
  }
  return Scan(x);
}

}  // namespace spherecover
