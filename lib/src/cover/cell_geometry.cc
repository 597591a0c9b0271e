// Copyright 2026 The spherecover Authors.
// The Voronoi cell of a lattice as halfspaces, and the process-wide cache of
// cells. See cover/cell_geometry_internal.h.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cover/cell_geometry_internal.h"
#include "spherecover/core/error.h"
#include "spherecover/lattice/closest_point.h"
#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/enumeration.h"

namespace spherecover::internal {
namespace {

constexpr int kMaxExactCellDim = 12;  // VoronoiRelevantVectors' limit
constexpr std::int64_t kMaxShortPairs = 4096;
constexpr std::size_t kMaxCachedCells = 64;  // CachedCellGeometry's entries (a few MB each at most)

mpq_class ToMpq(const Rational& r) {
  mpq_class q(mpz_class(static_cast<long>(r.num())), mpz_class(static_cast<long>(r.den())));
  q.canonicalize();
  return q;
}

}  // namespace

CellGeometry MakeCellGeometry(const Lattice& lattice, int max_exact_dim) {
  CellGeometry cell;
  cell.n = lattice.dim();
  cell.basis = lattice.basis();
  cell.rho = std::sqrt(lattice.covering_radius()->squared);
  std::vector<IntVector> pairs;
  // Without the exact cell: the squared length of a shortest vector.
  double shortest = std::numeric_limits<double>::infinity();
  if (cell.n <= std::min(max_exact_dim, kMaxExactCellDim)) {
    pairs = VoronoiRelevantVectors(lattice);
    cell.exact_cell = true;
  } else {
    // Any lattice vectors give valid halfspaces containing V(0). The
    // minimum is computed, not taken from the lattice file: it also gives
    // r_in below, and a stored value too large would claim a larger inner
    // ball than the cell has (a lattice file's min_norm is only checked
    // against cheap bounds when it is read).
    shortest = FindShortestVector(lattice).norm;
    try {
      pairs = ShortVectors(lattice, shortest * (1 + 1e-9), {/*max_vectors=*/400'000, true});
    } catch (const InvalidArgumentError&) {
      pairs.clear();
    }
    if (static_cast<std::int64_t>(pairs.size()) > kMaxShortPairs) pairs.resize(kMaxShortPairs);
    cell.decoder = MakeDecoder(lattice);
  }
  double min_len = std::numeric_limits<double>::infinity();
  const int m = 2 * static_cast<int>(pairs.size());
  cell.normals.resize(m, cell.n);
  cell.offsets.resize(m);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::VectorXd a = cell.basis * pairs[i].cast<double>();
    const double len = a.norm();
    min_len = std::min(min_len, len);
    for (int sign = 0; sign < 2; ++sign) {
      const int row = 2 * static_cast<int>(i) + sign;
      const double sg = sign == 0 ? 1.0 : -1.0;
      cell.normals.row(row) = sg * a.transpose() / len;
      cell.offsets[row] = len / 2;
      cell.vectors.push_back(sign == 0 ? IntVector(pairs[i]) : IntVector(-pairs[i]));
    }
  }
  // The relevant vectors of the exact cell include the shortest ones.
  min_len = std::min(min_len, std::sqrt(shortest));
  cell.r_in = std::isfinite(min_len) ? min_len / 2 : 0.0;
  const auto& cr = *lattice.covering_radius();
  if (cell.exact_cell && lattice.exact_gram() && cr.squared_exact) {
    cell.has_exact = true;
    const RationalMatrix& g = *lattice.exact_gram();
    cell.gram.assign(cell.n, std::vector<mpq_class>(cell.n));
    for (int i = 0; i < cell.n; ++i) {
      for (int j = 0; j < cell.n; ++j) cell.gram[i][j] = ToMpq(g(i, j));
    }
    cell.rho_squared = ToMpq(*cr.squared_exact);
  }
  return cell;
}

std::shared_ptr<const CellGeometry> CachedCellGeometry(const Lattice& lattice) {
  // The key is what MakeCellGeometry reads: the name (it picks the
  // decoder), the basis, the covering radius, the minimal norm and whether
  // the exact data exist, so a user's lattice that reuses a name with other
  // data gets its own entry. Exact values enter as their doubles' bytes and
  // the exact Gram matrix's and radius's mpq strings.
  std::string key = lattice.name() + '\0' + std::to_string(lattice.dim()) + '\0';
  auto bytes = [&key](const double* d, std::size_t count) {
    key.append(reinterpret_cast<const char*>(d), count * sizeof(double));
  };
  bytes(lattice.basis().data(), static_cast<std::size_t>(lattice.basis().size()));
  const auto& cr = *lattice.covering_radius();
  bytes(&cr.squared, 1);
  if (lattice.min_norm()) bytes(&*lattice.min_norm(), 1);
  key += lattice.min_norm() ? 'm' : '-';
  if (cr.squared_exact) key += ToMpq(*cr.squared_exact).get_str();
  if (const auto& g = lattice.exact_gram()) {
    for (Eigen::Index i = 0; i < g->rows(); ++i) {
      for (Eigen::Index j = 0; j < g->cols(); ++j) key += ToMpq((*g)(i, j)).get_str() + ',';
    }
  }
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const CellGeometry>> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  // Computed outside the lock: two threads may build the same cell, and the
  // first one stored is kept (both are the same).
  auto cell = std::make_shared<const CellGeometry>(MakeCellGeometry(lattice));
  std::lock_guard<std::mutex> lock(mutex);
  // A bound on the memory: a cell holds at most 2 x 8191 rows (A12*'s
  // relevant vectors; superset cells keep kMaxShortPairs pairs), some 2 MB.
  if (cache.size() >= kMaxCachedCells) cache.clear();
  return cache.emplace(key, std::move(cell)).first->second;
}

}  // namespace spherecover::internal
