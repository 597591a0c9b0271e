// Copyright 2026 The spherecover Authors.
// DistanceToCell, the least-distance solver's entry for the tests and the
// n-D certificate. See cover/least_distance_internal.h.
#include <Eigen/Core>
#include <algorithm>
#include <limits>

#include "cover/least_distance_internal.h"

namespace spherecover::internal {

CellDistance DistanceToCell(const CellGeometry& cell, const Eigen::VectorXd& z) {
  CellDistance out;
  const int m = static_cast<int>(cell.offsets.size());
  const double znorm = z.norm();
  out.lower_bound = std::max(0.0, znorm - cell.rho);
  out.estimate = znorm;
  if (m == 0) return out;
  Workspace ws(cell);
  ws.z = z;
  const double maxh = ComputeViolations(cell, &ws);
  if (maxh <= 0) {
    out.lower_bound = 0.0;
    out.estimate = 0.0;
    out.lambda = Eigen::VectorXd::Zero(m);
    return out;
  }
  const Distance d = SolveDistance(cell, znorm, maxh, EarlyExit{}, &ws);
  out.lower_bound = d.lower_bound;
  out.estimate = d.estimate;
  if (d.has_lambda) {
    out.lambda = ws.lambda;
  } else if (d.early == Early::kNone && ws.u.sum() > 0) {
    // 1 - h'u <= 0: the rows are infeasible (never for a lattice cell, which
    // contains 0; the n-D certificate asks about Voronoi faces, which may be
    // empty). u >= 0 still gives the valid inequality (A'u).x <= u'd, so
    // dist(z, polyhedron) >= u'h / |A'u| (infinite when A'u = 0).
    out.lambda = ws.u;
    const double gn = (cell.normals.transpose() * ws.u).norm();
    const double uh = ws.u.dot(ws.h);
    if (uh > 0) {
      out.lower_bound =
          std::max(out.lower_bound, gn > 0 ? uh / gn : std::numeric_limits<double>::infinity());
    }
  }
  return out;
}

}  // namespace spherecover::internal
