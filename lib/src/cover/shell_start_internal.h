// Copyright 2026 The spherecover Authors.
// Where the removal search (FewerBalls) starts above 3-D, shared by
// FewestCover (fewest_cover.cc) and the covering tables (table.cc).
#ifndef SPHERECOVER_COVER_SHELL_START_INTERNAL_H_
#define SPHERECOVER_COVER_SHELL_START_INTERNAL_H_

#include <cstdint>
#include <optional>

#include "spherecover/cover/ball_cover.h"
#include "spherecover/cover/shell_cover.h"

namespace spherecover::internal {

// Above 3-D the removal search starts from the shell cover: the lattice
// clips have 20-60 centres at the ratios a shell code reaches, and the
// removals' cost grows steeply with the count. It runs up to this
// dimension, where the exact n-D check certifies each step in about a
// second (5-D and 6-D searches from the cross-polytope removed nothing in
// 64-181 s: docs/covers.md).
inline constexpr int kMaxShellRefineDim = 4;

// The shell cover design FewerBalls starts from for `ball` and `eps`:
// PlanShellCover's, for 4 <= n <= kMaxShellRefineDim; nullopt in other
// dimensions or when no shell cover reaches R / eps. The callers decide
// whether it is worth refining (FewestPossible, their centre caps).
std::optional<ShellCoverDesign> PlanShellRefineStart(const Ball& ball, double eps,
                                                     const ShellCoverOptions& options = {});

// True if `count` balls are already the fewest that cover a ball in n-D:
// n + 1 (n or fewer centres leave a point of the sphere uncovered:
// MinimalCoveringRadius, docs/theory.md), so no removal can succeed.
inline bool FewestPossible(std::int64_t count, int n) { return count <= n + 1; }

}  // namespace spherecover::internal

#endif  // SPHERECOVER_COVER_SHELL_START_INTERNAL_H_
