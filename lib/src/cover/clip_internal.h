// Copyright 2026 The spherecover Authors.
// The clip test's per-candidate decision on a workspace (private): shared by
// the enumeration (Clip, clip.cc) and the sampled estimate (SampleClip,
// clip_estimate.cc), which decide candidates the same way.
#ifndef SPHERECOVER_COVER_CLIP_INTERNAL_H_
#define SPHERECOVER_COVER_CLIP_INTERNAL_H_

#include "cover/lattice_cover_internal.h"
#include "cover/least_distance_internal.h"

namespace spherecover::internal {

// The lattice points near the ball centre whose bisectors bound the cells'
// distances (clip.cc says which), into ws (ws->near, ws->near_norm2,
// ws->centre). Once per clip, before the candidates are decided.
void FindNearPoints(const ClipProblem& problem, Workspace* ws);

// Decide on a workspace prepared by FindNearPoints (Decide is this with a
// workspace of its own).
ClipDecision DecideWith(const ClipProblem& problem, const IntVector& k, ClipStats* stats,
                        Workspace* ws);

}  // namespace spherecover::internal

#endif  // SPHERECOVER_COVER_CLIP_INTERNAL_H_
