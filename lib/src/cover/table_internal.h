// Copyright 2026 The spherecover Authors.
// Covering-table internals (private): for the tests, and the JSON writers
// that the study shares.
#ifndef SPHERECOVER_COVER_TABLE_INTERNAL_H_
#define SPHERECOVER_COVER_TABLE_INTERNAL_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "spherecover/cover/table.h"

namespace spherecover::internal {

// The JSON of CoveringTableOptionsJson, as a value (for writers that embed
// it: the study's rows).
nlohmann::json TableOptionsToJson(const CoveringTableOptions& options);

// Writes count c as the fields name, name_exact (null when not computed),
// name_method and name_seconds of *j: a covering-table row's, and a study
// row's, layout.
void PutTableCount(nlohmann::json* j, const std::string& name, const TableCount& c);

// Sets row->shell, shell_code, best and best_method from the row's other
// fields (table.h): called by ComputeCoveringTableRow and on every row read.
// With with_shell false the shell count is left not computed, so best is the
// fewest of the other counts (the study's --lattice-only).
void DeriveCertifiedCounts(CoveringTableRow* row, bool with_shell = true);

// A row's lower_bound (table.h): ceil((R/eps)^n) in exact arithmetic,
// saturating at the largest int64, and at least n + 1 when ratio > 1.
std::int64_t CoveringLowerBound(double ratio, int n);

// RegularSimplexVertexAngle(n) computed with `quadrature` Gauss-Legendre
// nodes per level and `chebyshev` interpolation nodes (the library uses 40
// and 48), so that a test can check the convergence of the Schlaefli
// recursion. Throws InvalidArgumentError unless 1 <= n <= 32.
double RegularSimplexVertexAngleAtOrder(int n, int quadrature, int chebyshev);

}  // namespace spherecover::internal

#endif  // SPHERECOVER_COVER_TABLE_INTERNAL_H_
