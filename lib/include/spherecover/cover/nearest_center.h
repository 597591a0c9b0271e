// Copyright 2026 The spherecover Authors.
/// \file
/// The nearest centre of a cover to a measured state: the controller's step
/// at each horizon boundary (paper Sec. III-A: "pick the policy associated
/// with the ball centre closest to its current position").
///
/// For a lattice cover (BallCover::frame valid) the query is one exact
/// closest-point decode (closest_point.h): the nearest lattice point of the
/// scaled, shifted lattice. It is a centre of the cover whenever the query
/// lies in the covered ball, because the clip keeps every lattice point
/// whose Voronoi cell meets the ball. Otherwise, and for non-lattice covers,
/// a linear scan over the centres (N is at most the number of policies a
/// horizon can afford, so the scan is cheap next to N OCP solves).
/// Distances are in the cover's norm (Euclidean, or |.|_P for an ellipsoid).
#ifndef SPHERECOVER_COVER_NEAREST_CENTER_H_
#define SPHERECOVER_COVER_NEAREST_CENTER_H_

#include <Eigen/Core>
#include <memory>
#include <unordered_map>

#include "spherecover/cover/ball_cover.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {

/// The answer of NearestCenterIndex::Nearest.
struct NearestCenterResult {
  int index = -1;         ///< column of BallCover::centers
  double distance = 0.0;  ///< in the cover's norm
  bool decoded = false;   ///< found by the lattice decoder (else by scan)
};

/// Finds the nearest centre of a cover to a point: by one lattice decode
/// when the cover has a valid LatticeFrame and its lattice is given, else by
/// a linear scan of the centres.
///
/// Immutable after construction; Nearest() may be called from many threads.
class NearestCenterIndex {
 public:
  /// Keeps a copy of the cover. `lattice` (may be null) must be the lattice
  /// the cover was built from when cover.frame is valid; a decoder is then
  /// built once. Throws InvalidArgumentError if the cover has no centres or
  /// the lattice's dimension differs.
  explicit NearestCenterIndex(BallCover cover, const Lattice* lattice = nullptr);

  /// Thread-safe. Throws InvalidArgumentError if x has the wrong size or is
  /// not finite.
  NearestCenterResult Nearest(const Eigen::VectorXd& x) const;
  /// The indexed cover (the index's own copy).
  const BallCover& cover() const { return cover_; }
  /// True when queries are answered by the lattice decoder, false when by
  /// scanning (no valid frame or no lattice given).
  bool uses_decoder() const { return decoder_ != nullptr; }

 private:
  double Distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  NearestCenterResult Scan(const Eigen::VectorXd& x) const;

  BallCover cover_;
  Eigen::MatrixXd basis_;      ///< lattice Cholesky frame
  Eigen::MatrixXd basis_inv_;  ///< to integer coordinates
  Eigen::MatrixXd back_inv_;   ///< x - c -> y
  std::unique_ptr<ClosestPointDecoder> decoder_;
  struct KeyHash {
    std::size_t operator()(const std::vector<long long>& k) const;
  };
  std::unordered_map<std::vector<long long>, int, KeyHash> by_key_;
};

}  // namespace spherecover

#endif  // SPHERECOVER_COVER_NEAREST_CENTER_H_
