// Copyright 2026 The spherecover Authors.
// Study internals (private): for the tests.
#ifndef SPHERECOVER_MPC_STUDY_INTERNAL_H_
#define SPHERECOVER_MPC_STUDY_INTERNAL_H_

#include "spherecover/cover/table.h"
#include "spherecover/mpc/study.h"

namespace spherecover::mpc::internal {

// Sets row->n_centers, n_centers_kind, n_centers_from and n_centers_lattice
// (study.h) from a covering-table row whose shell and best are derived
// (internal::DeriveCertifiedCounts, as ComputeCoveringTableRow leaves
// them): its best, or with shell_covers false the best of its counts other
// than the shell's. Leaves the four fields alone when no count is computed.
// Throws std::logic_error if best_method names none of the row's counts.
void SetCenterCount(const CoveringTableRow& table_row, bool shell_covers, StudyRow* row);

}  // namespace spherecover::mpc::internal

#endif  // SPHERECOVER_MPC_STUDY_INTERNAL_H_
