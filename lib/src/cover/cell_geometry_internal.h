// Copyright 2026 The spherecover Authors.
// The Voronoi cell of a lattice as halfspaces (private), the geometry that
// the clip test (lattice_cover_internal.h) and the n-D certificate read, and
// the distance from a point to it (least_distance_internal.h solves it).
#ifndef SPHERECOVER_COVER_CELL_GEOMETRY_INTERNAL_H_
#define SPHERECOVER_COVER_CELL_GEOMETRY_INTERNAL_H_

#include <gmpxx.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "spherecover/lattice/enumeration.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {
class ClosestPointDecoder;
}  // namespace spherecover

namespace spherecover::internal {

// The Voronoi cell V(0) of a lattice at its stored scale, as (a superset
// cut out by) halfspaces n_j . x <= d_j with unit normals n_j = B v_j / |B v_j|
// and d_j = |B v_j| / 2, both signs of each vector.
struct CellGeometry {
  int n = 0;
  Eigen::MatrixXd basis;           // upper triangular (Lattice::basis())
  Eigen::MatrixXd normals;         // m x n, unit rows
  Eigen::VectorXd offsets;         // m
  std::vector<IntVector> vectors;  // m signed coefficient vectors
  bool exact_cell = false;         // the rows are all Voronoi-relevant vectors
  double rho = 0.0;                // covering radius (stored scale)
  double r_in = 0.0;               // half the minimal distance
  // Exact data for the tie-breaking check (empty if unavailable).
  bool has_exact = false;
  std::vector<std::vector<mpq_class>> gram;  // exact Gram matrix
  mpq_class rho_squared;
  // Exact decoder (Cholesky frame) for the cutting planes of a superset
  // cell (exact_cell false); null otherwise.
  std::shared_ptr<const ClosestPointDecoder> decoder;
};
// The exact cell from the Voronoi-relevant vectors up to max_exact_dim (the
// default is VoronoiRelevantVectors' limit, 12); above it, the superset from
// the shortest vectors with the decoder's cutting planes. Tests pass a
// smaller max_exact_dim to compare the two in the same dimension.
CellGeometry MakeCellGeometry(const Lattice& lattice, int max_exact_dim = 12);
// MakeCellGeometry(lattice) once per process for each lattice (keyed by its
// name and data, so a user's lattice that reuses a name is its own entry);
// thread-safe. The counts and covers of lattice_cover.h take their cells
// from it.
std::shared_ptr<const CellGeometry> CachedCellGeometry(const Lattice& lattice);

// Distance-to-cell evaluation of z (the ball centre relative to the lattice
// point) against V(0): a rigorous lower bound and the solver's estimate.
struct CellDistance {
  double lower_bound = 0.0;  // a valid lower bound on dist(z, V(0))
  double estimate = 0.0;     // |z - projection| from the LDP solution
  Eigen::VectorXd lambda;    // multipliers (size m) of the normalised rows; for
                             // infeasible rows, the NNLS multipliers u that
                             // prove it (u >= 0, u'h > 0 = |A'u| up to rounding)
};
CellDistance DistanceToCell(const CellGeometry& cell, const Eigen::VectorXd& z);

}  // namespace spherecover::internal

#endif  // SPHERECOVER_COVER_CELL_GEOMETRY_INTERNAL_H_
