// Copyright 2026 The spherecover Authors.
// The paper's Sec. IV (issue 7) on the examples beyond two dimensions:
// Definition 2 margins of one closed loop, the robust CLF condition (10)
// over the admissible set of a system whose obstacles live in a projection
// of the state, and the optimistic cost (11) beside the nominal and true
// costs, as JSON. Private to apps/examples.
//
// Why these are not the library's calls as they stand: CheckRobustClf
// (clf.h) and CheckClosedLoopFeasibility (feasibility.h) take a SphereWorld
// of the state's own dimension, while here the admissible set is a product
// (positions in W \ O of R^2 or R^3, times headings or velocities in a
// box) and the obstacles constrain only the positions. The feasibility
// margins are therefore computed on the projected closed loop (exact for
// Definition 2, which is about positions), and the CLF check passes the
// product set (membership and sampler) to the general form of the
// library's CheckRobustClf (clf.h, ClfSampledSet).
#ifndef SPHERECOVER_APPS_EXAMPLES_SECTION4_H_
#define SPHERECOVER_APPS_EXAMPLES_SECTION4_H_

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "example_common.h"
#include "spherecover/mpc/clf.h"
#include "spherecover/mpc/closed_loop.h"
#include "spherecover/mpc/feasibility.h"
#include "spherecover/mpc/ocp.h"
#include "spherecover/mpc/optimistic.h"

namespace spherecover::examples {

// The closed loop with every state (true and nominal) and cover centre
// replaced by its projection; boundaries are projected too. The margins of
// Definition 2 of the projection are those of the positions.
mpc::ClosedLoopResult ProjectClosedLoop(const mpc::ClosedLoopResult& loop,
                                        const PositionProjection& projection);

// The Definition 2 margins of a closed loop (nominal, true, tube; with the
// nearest boundary, where and when) as JSON, with their minimum as
// "margin".
nlohmann::json FeasibilityJson(const mpc::ClosedLoopFeasibility& f);

// Definition 2 of the representative loop in position space:
// CheckClosedLoopFeasibility of ProjectClosedLoop(loop) with the tube
// started at eps0 on the first horizon (and after a violation), eps
// otherwise, and as speed bound the largest of problem.speed_bound over the
// applied plans of all horizons (full state, knots on [0, delta]).
mpc::ClosedLoopFeasibility CheckRepresentativeFeasibility(const MonteCarloProblem& problem,
                                                          const mpc::ClosedLoopResult& loop);

// The admissible set of the CLF check: positions (the coordinates
// `projection.coords`) in world's free space at clearance >= margin, the
// other coordinates `free_coords` in the box [lower, upper].
struct ProductSet {
  const mpc::SphereWorld* world = nullptr;
  PositionProjection projection;
  std::vector<int> free_coords;
  Eigen::VectorXd lower, upper;  // of the free coordinates
  double margin = 0.0;
  bool Contains(const Eigen::VectorXd& x) const;
};

// The empirical check of (10) (clf.h header) over a ProductSet: the
// general CheckRobustClf with set.Contains as membership, `samples` points
// (positions from world.SampleAdmissible(samples, margin, seed), the free
// coordinates uniform in their box from a generator seeded with
// seed ^ 0xC2B2AE3D27D4EB4F), scale = the workspace radius, tolerance 0 and
// the given ascent effort; the result's method names the product sampling.
// `visit`, if set, sees every random sample and its c(x) (for
// example-specific statistics of where (10) fails). The result's failing_*
// fields describe the failing random samples; kind is "empirical".
mpc::ClfCheck CheckRobustClfOnProduct(
    const mpc::System& system, const mpc::DifferentiableMap& V, const mpc::DifferentiableMap& q,
    const ProductSet& set, int samples, std::uint64_t seed, int ascent_starts = 8,
    int ascent_iterations = 100,
    const std::function<void(const Eigen::VectorXd&, double)>& visit = {});

// c(x) of (10) (RobustClfValue) at every logged true state of a closed
// loop: the largest value, its time and state, the number of states and of
// those with c > 0, and the first and last time with c > 0. This is where
// the condition matters to the run, beside the sampled set.
nlohmann::json ClfAlongTrajectory(const mpc::System& system, const mpc::DifferentiableMap& V,
                                  const mpc::DifferentiableMap& q,
                                  const mpc::ClosedLoopResult& loop);

// The ClfCheck as JSON (worst, worst_state, worst_input, samples, seed,
// holds, kind, failing count, fraction, box, centroid, radius).
nlohmann::json ClfJson(const mpc::ClfCheck& c);

// (11) beside the nominal and the true cost: CompareOptimisticCost for
// each of the inscribed box (an upper bound on J~*_T) and the circumscribed
// box (a lower bound), from x0 over options.horizon, the true cost under g;
// with the feasibility (Definition 2, positions) of the nominal, optimistic
// and true trajectories at the knots.
nlohmann::json OptimisticJson(const mpc::System& system, const mpc::OcpOptions& options,
                              const Eigen::VectorXd& x0, const mpc::Perturbation& g,
                              const mpc::SphereWorld& world, const PositionProjection& projection,
                              std::string* brief);

}  // namespace spherecover::examples

#endif  // SPHERECOVER_APPS_EXAMPLES_SECTION4_H_
